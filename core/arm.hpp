#pragma once
// Joint-space types of the 6-axis arm. Joint angles in rad, in the D-H convention of
// firmware/robot (joint 1 = base).
#include <Eigen/Core>

namespace aca {

inline constexpr int kArmJoints = 6;

using JointVector = Eigen::Matrix<double, kArmJoints, 1>;

}  // namespace aca
