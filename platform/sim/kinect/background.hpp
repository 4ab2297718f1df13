#pragma once
// The static part of the simulated cell: a floor, walls and a table, in the base frame.
// Defaults: a cell of about 4 x 4 m around the robot base at the origin, seen from the paper's
// camera mounting point (2.1, 1.6, 1.6): the floor z = 0, two walls on the far side (x = -1.8 m and
// y = -1.8 m, facing the camera) and a 1.2 x 0.6 x 0.75 m table beside the robot. Planes are
// infinite; the camera must be inside the room for the nearest hit to be the right surface.
#include <array>

#include "platform/sim/kinect/primitives.hpp"

namespace aca::sim {

struct KinectBackground {
  static constexpr int kMaxPlanes = 6;
  static constexpr int kMaxBoxes = 4;
  std::array<Plane, kMaxPlanes> planes{};
  int plane_count = 0;
  std::array<Box, kMaxBoxes> boxes{};
  int box_count = 0;
};

inline KinectBackground default_cell_background() {
  KinectBackground bg;
  bg.planes[0] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()};          // floor
  bg.planes[1] = {Eigen::Vector3d(-1.8, 0.0, 0.0), Eigen::Vector3d::UnitX()};  // back wall
  bg.planes[2] = {Eigen::Vector3d(0.0, -1.8, 0.0), Eigen::Vector3d::UnitY()};  // side wall
  bg.plane_count = 3;
  bg.boxes[0] = {Eigen::Vector3d(-1.4, 0.5, 0.0), Eigen::Vector3d(-0.8, 1.7, 0.75)};  // table
  bg.box_count = 1;
  return bg;
}

}  // namespace aca::sim
