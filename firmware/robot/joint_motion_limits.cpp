#include "firmware/robot/joint_motion_limits.hpp"

#include <algorithm>
#include <cmath>

namespace aca {

JointVector limit_joint_motion(const JointLimits& limits, const JointVector& q_rad,
                               const JointVector& qd_previous_radps,
                               const JointVector& qd_wanted_radps, double dt_s,
                               JointVector& q_next_rad) {
  // One scale for the whole step, so its direction (the one the planner and the separation
  // guard chose) is kept; only its size shrinks until no joint speeds up faster than qdd_max.
  // Slowing down is never delayed: it is what the guard asks for.
  double scale = 1.0;
  for (int j = 0; j < kArmJoints; ++j) {
    const double v = qd_wanted_radps[j];
    const double prev = qd_previous_radps[j];
    const double step = limits.qdd_max_radps2[j] * dt_s;
    const double allowed = std::min(v * prev > 0.0 ? std::abs(prev) + step : step,
                                    limits.qd_max_radps[j]);
    if (std::abs(v) > allowed) scale = std::min(scale, allowed / std::abs(v));
  }
  const JointVector qd = scale * qd_wanted_radps;
  q_next_rad = (q_rad + qd * dt_s).cwiseMax(limits.q_min_rad).cwiseMin(limits.q_max_rad);
  return (q_next_rad - q_rad) / dt_s;
}

}  // namespace aca
