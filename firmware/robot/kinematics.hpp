#pragma once
// Forward kinematics and geometric Jacobians of the GRB3016 in the standard (distal) D-H
// convention: frame i is fixed to link i, and
//   base_T_i = base_T_(i-1) * Rz(q_i + theta_offset_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i).
// Joint i turns about z of frame i-1. Frame 0 is the base (z up, x forward), frame 6 the flange.
// Allocation-free, fixed-size.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/arm.hpp"
#include "firmware/robot/robot_config.hpp"

namespace aca {

inline constexpr int kArmLinks = kArmJoints + 1;  // link 0 = base ... link 6 = flange
inline constexpr int kFlangeLink = kArmJoints;

// frames[i] = base_T_i, i = 0 (identity) .. 6 (flange).
using LinkFrames = std::array<Eigen::Isometry3d, kArmLinks>;
// Rows 0-2: linear velocity of the point; rows 3-5: angular velocity of the link (base frame).
using Jacobian6 = Eigen::Matrix<double, 6, kArmJoints>;

// The arm's model: D-H table, limits, capsules and IK parameters (copied from the config).
class RobotModel {
 public:
  explicit RobotModel(const RobotConfig& config) : config_(config) {}
  const RobotConfig& config() const { return config_; }
  const DhTable& dh() const { return config_.dh; }
  const JointLimits& limits() const { return config_.limits; }

 private:
  RobotConfig config_;
};

// One D-H step: (i-1)_T_i for joint variable q.
Eigen::Isometry3d dh_transform(const DhRow& row, double q_rad);

void forward_kinematics(const RobotModel& model, const JointVector& q, LinkFrames& frames);

// Pose of the flange (base_T_6).
Eigen::Isometry3d flange_pose(const RobotModel& model, const JointVector& q);

// Geometric Jacobian of a point rigidly attached to `link` (given in the base frame at the
// configuration of `frames`): column i (joint i+1) is [z_i x (p - o_i); z_i] for joints that move
// the link, zero for the joints beyond it.
void point_jacobian(const LinkFrames& frames, int link, const Eigen::Vector3d& p_base,
                    Jacobian6& jacobian);

// The flange's Jacobian at q (position of the flange origin, angular velocity of the flange).
void flange_jacobian(const RobotModel& model, const JointVector& q, Jacobian6& jacobian);

}  // namespace aca
