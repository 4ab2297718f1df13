#pragma once
// The controller's own stop (IEC 60204-1 stop category 2 on the way to an orderly shutdown):
// the commanded joint positions brought to standstill at a bounded deceleration per joint, so
// that the drives follow a ramp instead of a jump to where the arm was last measured.
#include "core/arm.hpp"

namespace aca {

class StopRamp {
 public:
  // Starts from the last command and the joints' velocities; decel_rad_s2 > 0 per joint.
  void start(const JointVector& q_cmd_rad, const JointVector& velocity_rad_s,
             const JointVector& decel_rad_s2);
  // One period of dt_s: the next command (each joint's speed reduced by decel * dt, not past 0).
  const JointVector& step(double dt_s);
  bool stopped() const { return velocity_rad_s_.isZero(0.0); }
  const JointVector& q_rad() const { return q_rad_; }

 private:
  JointVector q_rad_ = JointVector::Zero();
  JointVector velocity_rad_s_ = JointVector::Zero();
  JointVector decel_rad_s2_ = JointVector::Zero();
};

}  // namespace aca
