#pragma once
// Closed-loop inverse kinematics in the spirit of Antonelli, Chiaverini, Fusco 2003 (IEEE TRA
// 19:162): a first-order CLIK that keeps tracking the path while joints run into their limits.
//
// Per step, with J the flange Jacobian at q:
//   x_p = v_d + Kp e_p,  x_o = w_d + Ko e_o                    (feed-forward + feedback)
//   qd  = Jp# x_p + (Jo N1)# (x_o - Jo Jp# x_p),  N1 = I - Jp# Jp
// i.e. the position task has priority and the orientation is realised in its null space. Every
// pseudo-inverse is damped least squares, lambda^2 = (1 - (sigma_min/eps)^2) lambda_max^2 below
// the threshold eps (sigma_min of that task's Jacobian), so the step stays bounded through
// singularities. Joint limits: a joint whose step would cross its position limit (minus a margin)
// is held at the limit and dropped from both tasks, which the remaining joints then re-solve (as
// in the paper's reference: the task is kept, the joint is released from it). Velocity limits
// are met by scaling the whole qd uniformly, which keeps the direction (the path) and only slows
// it; velocity_scale tells the path to slow down accordingly.
// Fixed 6x6, no heap.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "firmware/robot/kinematics.hpp"

namespace aca {

// Desired flange pose and its velocity (base frame).
struct PoseTarget {
  Eigen::Vector3d p_base_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_base_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_base_radps = Eigen::Vector3d::Zero();
};

struct IkStepResult {
  JointVector qd_radps = JointVector::Zero();    // within the velocity limits
  JointVector q_next_rad = JointVector::Zero();  // q + qd dt, within the position limits
  double position_error_m = 0.0;                 // of q (before the step)
  double orientation_error_rad = 0.0;            // of q
  double velocity_scale = 1.0;      // uniform slow-down applied for the velocity limits
  unsigned clamped_joints = 0;      // bit j: joint j held at a position limit
  double sigma_min_position = 0.0;  // smallest singular value of the position Jacobian
};

// One control-cycle step towards `target` (the pose at the end of this cycle's start, with the
// path velocity as feed-forward).
IkStepResult ik_step(const RobotModel& model, const JointVector& q, const PoseTarget& target,
                     double dt_s);

struct IkSolveResult {
  JointVector q_rad = JointVector::Zero();
  int iterations = 0;
  bool converged = false;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

// Iterates damped Newton steps (the same task-priority resolution, unit gain, at most
// solve_max_step_rad per joint) from seed until the flange is within the configured tolerances
// of target or solve_max_iterations are spent. Respects the joint position limits.
IkSolveResult solve_ik(const RobotModel& model, const JointVector& seed,
                       const Eigen::Isometry3d& target);

}  // namespace aca
