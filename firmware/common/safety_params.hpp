#pragma once
// The paper's safety parameters (Du et al. 2018, "Experiment"), loaded from the config.

namespace aca {

struct SafetyParams {
  double v_h_danger_mps = 0.2;  // human approach speed above which the arm keeps away (case 1)
  double v_r_max_mps = 2.0;     // end-effector speed limit
  double d_hr_min_m = 0.2;      // minimum human-robot distance
};

}  // namespace aca
