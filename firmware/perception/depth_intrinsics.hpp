#pragma once
// Pinhole model of the Kinect v1 depth camera at 640x480, the firmware's copy of the numbers the
// simulated renderer uses (platform/sim/kinect/intrinsics.hpp; a test checks they agree):
// 57 x 43 degree field of view, fx from the horizontal FOV, fy from the vertical one, principal
// point (W/2 - 0.5, H/2 - 0.5). Pixel (col, row) back-projects with depth z (along the optical
// axis) to x = (col - cx) z / fx, y = (row - cy) z / fy in the Kinect optical frame.
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace aca::perception {

struct DepthIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

inline DepthIntrinsics kinect_depth_intrinsics() {
  constexpr double kHfovRad = 57.0 * std::numbers::pi / 180.0;
  constexpr double kVfovRad = 43.0 * std::numbers::pi / 180.0;
  DepthIntrinsics k;
  k.fx = 0.5 * k.width / std::tan(0.5 * kHfovRad);
  k.fy = 0.5 * k.height / std::tan(0.5 * kVfovRad);
  k.cx = 0.5 * k.width - 0.5;
  k.cy = 0.5 * k.height - 0.5;
  return k;
}

inline Eigen::Vector3f back_project(const DepthIntrinsics& k, double col, double row, float z_m) {
  return {static_cast<float>((col - k.cx) / k.fx) * z_m,
          static_cast<float>((row - k.cy) / k.fy) * z_m, z_m};
}

}  // namespace aca::perception
