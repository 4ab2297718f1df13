#pragma once
// Ground truth of one simulated human at one instant, in the robot base frame. Stays in the
// simulation: the controller sees it only through its sensors.
#include <Eigen/Core>
#include <array>

#include "core/skeleton.hpp"

namespace aca::sim {

// A person's build: what the cell's body (truth_body.hpp) is made of besides the joints.
struct HumanBuild {
  double stature_m = 1.75;
  double girth = 1.0;  // circumferences relative to the 50th percentile (slim < 1 < heavy)
};

struct HumanTruth {
  bool present = false;  // in the cell at all (not yet entered / already left: false)
  HumanBuild build;
  std::array<Eigen::Vector3d, kJointCount> joint_base_m{};
  std::array<Eigen::Vector3d, kJointCount> velocity_base_mps{};
};

}  // namespace aca::sim
