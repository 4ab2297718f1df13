#pragma once
// Pieces shared by both planners: damped least squares, the velocity limits, the final step
// through the separation guard. Internal to firmware/planning.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "firmware/common/section_timer.hpp"
#include "firmware/planning/plan.hpp"

namespace aca::planning {

// qd = J^T (J J^T + lambda^2 I)^-1 v: the damped least-squares solution of J qd = v.
template <int K>
JointVector dls(const Eigen::Matrix<double, K, kArmJoints>& j, const Eigen::Matrix<double, K, 1>& v,
                double lambda) {
  const SectionTimer::Scope timed(ik_section_timer());
  Eigen::Matrix<double, K, K> a = j * j.transpose();
  a.diagonal().array() += lambda * lambda;
  return j.transpose() * a.ldlt().solve(v);
}

// Linear velocity of the point rigidly attached to `link` at p, per joint velocity (3x6).
Eigen::Matrix<double, 3, kArmJoints> point_jacobian3(const LinkFrames& frames, int link,
                                                     const Eigen::Vector3d& p_base);

// Scales qd uniformly so every joint is within its velocity limit and the flange (and every
// capsule end, through `max_point_speed`) within v_max; joints that would cross a position
// limit (with the IK's margin) in dt are stopped.
JointVector limit_velocity(const RobotModel& model, const LinkFrames& frames, const JointVector& q,
                           JointVector qd, double v_max_mps, double dt_s);

// Largest linear speed of the arm's capsule end points at qd.
double max_point_speed(const RobotModel& model, const LinkFrames& frames, const JointVector& qd);

// Brings qd to zero at the joints' deceleration limits (STOP).
JointVector decelerate(const RobotModel& model, const JointVector& qd_last, double dt_s);

// q_next = q + qd dt through the separation guard, over set-points within the drives'
// acceleration limits (guard_reachable_step); inside D_HR_min a protective stop (braking at the
// drives' limits). Fills the common PlanStep fields.

// The attractive twist towards `target` (feed-forward + proportional), linear part capped.
Eigen::Matrix<double, 6, 1> attraction(const Eigen::Isometry3d& flange, const PoseTarget& target,
                                       double k_p, double k_o, double v_cap_mps);

PlanStep finish_step(const PlanInput& in, PlannerState& state, const LinkFrames& frames,
                     const JointVector& qd, PlanStep step);

}  // namespace aca::planning
