#pragma once
// Ground truth of one simulated human at one instant, in the robot base frame. Stays in the
// simulation: the controller sees it only through its sensors.
#include <Eigen/Core>
#include <array>

#include "firmware/common/skeleton.hpp"

namespace aca::sim {

struct HumanTruth {
  bool present = false;  // in the cell at all (not yet entered / already left: false)
  std::array<Eigen::Vector3d, kJointCount> joint_base_m{};
  std::array<Eigen::Vector3d, kJointCount> velocity_base_mps{};
};

}  // namespace aca::sim
