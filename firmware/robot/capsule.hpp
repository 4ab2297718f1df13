#pragma once
// A capsule: every point within radius_m of the segment [a_base_m, b_base_m] (base frame).
// The shared shape of the arm's links for geometry, planning and the renderer.
#include <Eigen/Core>

namespace aca {

struct Capsule {
  Eigen::Vector3d a_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_base_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

}  // namespace aca
