#pragma once
// Shapes the simulated Kinect sees, all in the robot base frame (metres).
//   Capsule:  the points within radius_m of segment a-b (the arm's links): the firmware's
//             aca::Capsule (firmware/robot/capsule.hpp), so the arm model is drawn as planned.
//   Cylinder: a finite cylinder of radius_m around segment a-b with FLAT end caps (a human bone).
//   Plane:    an infinite plane through point_base_m with normal normal_base (floor, walls).
//   Box:      an axis-aligned box (a table).
#include <Eigen/Core>

#include "firmware/robot/capsule.hpp"

namespace aca::sim {

using Capsule = ::aca::Capsule;

struct Cylinder {
  Eigen::Vector3d a_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_base_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct Plane {
  Eigen::Vector3d point_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_base = Eigen::Vector3d::UnitZ();
};

struct Box {
  Eigen::Vector3d min_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_base_m = Eigen::Vector3d::Zero();
};

}  // namespace aca::sim
