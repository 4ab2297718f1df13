#pragma once
// Configuration of the planners (APF and the Flacco 2012 baseline). Every value is an ASSUMPTION
// (the paper gives none), chosen for the GRB3016 at a 4 ms cycle and explained in
// docs/avoidance.md. Read from [planning.apf] / [planning.flacco] (platform/config).
#include <cstdint>

namespace aca {

// Which planner the loop runs: the paper's rule table + APF, or the Flacco 2012 baseline.
enum class Strategy : std::uint8_t { kExpert, kFlacco };

struct ApfConfig {
  double attract_gain_per_s = 3.0;    // EE position error -> EE velocity
  double orient_gain_per_s = 3.0;     // EE orientation error -> angular velocity
  double orientation_weight = 0.3;    // of the orientation rows in the EE least squares
  double damping = 0.05;              // DLS damping (rad/s per m/s scale)
  double d_obs_m = 0.5;               // protective distance of eq. 22: repulsion active below
  double d_safe_m = 0.3;              // the constraint's floor: D_HR_min + 0.1 m margin
  double repulse_max_mps = 0.6;       // repulsive speed of a control point at d_safe
  double damper_gain_per_s = 4.0;     // eq. 22 as a velocity damper: approach <= k (d - d_safe)
  double sphere_horizon_s = 0.6;      // case 2: reach over this horizon ...
  double sphere_min_speed_mps = 0.2;  // ... at least at v_h_danger (the case's upper bound)
  double return_speed_mps = 0.5;      // RETURN: EE speed cap on the way back (path cruise) ...
  double return_gain_per_s = 6.0;     // ... and its gain to the held path point (0.3 m in 0.6 s)
  double keep_away_gain_per_s = 2.0;  // KEEP_AWAY: extra retreat per metre inside d_safe
  // Local minimum: the EE got no closer than `progress_m` to the target in `window_s` while the
  // target is farther than `goal_tolerance_m` -> escape tangentially for `escape_s`; still stuck
  // after `blocked_after_s` of escaping -> every direction blocked.
  double lm_window_s = 0.6;
  double lm_progress_m = 0.01;
  double goal_tolerance_m = 0.03;
  double tangential_speed_mps = 0.25;
  double escape_s = 1.0;
  double blocked_after_s = 2.0;
  // STOP is released once the probe's feasible flange velocity towards the target exceeds this.
  double stop_release_progress_mps = 0.05;
  double constraint_tolerance_mps = 0.02;  // residual of the projection that counts as infeasible
  int projection_sweeps = 6;
};

struct FlaccoConfig {
  // Repulsive magnitude V_max / (1 + exp((|D| 2 / rho - 1) alpha)) (Flacco et al. 2012).
  double v_max_mps = 0.8;
  double rho_m = 0.4;
  double alpha = 6.0;
  double attract_gain_per_s = 3.0;
  double orient_gain_per_s = 3.0;
  double damping = 0.05;
  // The obstacle-velocity term (docs/avoidance.md, section 4): the repulsive magnitude grows by
  // gain x risk x the obstacle's approach speed along D, risk = v(D) / V_max of the same control
  // point. 1: a control point deep in the region of influence retreats at the person's approach
  // speed on top of v(D); 0: the distance-only magnitude.
  double obstacle_velocity_gain = 1.0;
  // Repulsion counts as "active" above this fraction of v_max (off below half of it): each
  // activation is one re-planning for Table 2's avoidance number.
  double active_fraction = 0.1;
};

struct PlanningConfig {
  ApfConfig apf;
  FlaccoConfig flacco;
  double on_path_tolerance_m = 0.01;  // RETURN ends (kOnPath) within this of the old path
};

}  // namespace aca
