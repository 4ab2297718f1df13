#include "firmware/control/stop_ramp.hpp"

#include <algorithm>
#include <cmath>

namespace aca {

void StopRamp::start(const JointVector& q_cmd_rad, const JointVector& velocity_rad_s,
                     const JointVector& decel_rad_s2) {
  q_rad_ = q_cmd_rad;
  velocity_rad_s_ = velocity_rad_s;
  decel_rad_s2_ = decel_rad_s2;
  // Non-finite feedback cannot be ramped down: stand still at once (the drives hold).
  for (int j = 0; j < kArmJoints; ++j) {
    if (!std::isfinite(velocity_rad_s_[j])) velocity_rad_s_[j] = 0.0;
  }
}

const JointVector& StopRamp::step(double dt_s) {
  for (int j = 0; j < kArmJoints; ++j) {
    const double v = velocity_rad_s_[j];
    const double dv = std::min(std::abs(v), decel_rad_s2_[j] * dt_s);
    const double v_next = v - std::copysign(dv, v);
    // Trapezoidal: the mean speed over the period moves the command.
    q_rad_[j] += 0.5 * (v + v_next) * dt_s;
    velocity_rad_s_[j] = v_next;
  }
  return q_rad_;
}

}  // namespace aca
