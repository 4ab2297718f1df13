#include "firmware/control/reduced_speed.hpp"

namespace aca {

// The flange's motion is not linear in the joint step: a few passes of the ratio converge.
JointVector limit_flange_step(const RobotModel& robot, const JointVector& q_from_rad,
                              const JointVector& q_to_rad, double max_step_m) {
  constexpr int kMaxPasses = 4;
  const Eigen::Vector3d from_base_m = flange_pose(robot, q_from_rad).translation();
  JointVector q = q_to_rad;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    const double step_m = (flange_pose(robot, q).translation() - from_base_m).norm();
    if (step_m <= max_step_m) return q;
    q = q_from_rad + (max_step_m / step_m) * (q - q_from_rad);
  }
  return q;
}

}  // namespace aca
