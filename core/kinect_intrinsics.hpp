#pragma once
// Pinhole model of the Kinect v1 depth camera, the one copy the simulated renderer, perception and
// calibration share: 57 x 43 degree field of view, the focal lengths from the two FOVs separately
// (fx from the horizontal, fy from the vertical, so the frustum is exactly 57 x 43 degrees; at
// 640x480 fx = 589.4 px, fy = 609.3 px), principal point (W/2 - 0.5, H/2 - 0.5). Pixel (col, row)
// has its centre at u = col, v = row; a point (x, y, z) of the Kinect optical frame projects to
// u = fx x / z + cx, v = fy y / z + cy, and back-projects with depth z to x = (u - cx) z / fx,
// y = (v - cy) z / fy (see docs/kinect_sim.md).
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace aca {

inline constexpr double kKinectHfovRad = 57.0 * std::numbers::pi / 180.0;
inline constexpr double kKinectVfovRad = 43.0 * std::numbers::pi / 180.0;

enum class KinectResolution { k640x480, k320x240 };

struct KinectIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

inline KinectIntrinsics kinect_intrinsics(
    KinectResolution resolution = KinectResolution::k640x480) {
  KinectIntrinsics k;
  k.width = resolution == KinectResolution::k640x480 ? 640 : 320;
  k.height = resolution == KinectResolution::k640x480 ? 480 : 240;
  k.fx = 0.5 * k.width / std::tan(0.5 * kKinectHfovRad);
  k.fy = 0.5 * k.height / std::tan(0.5 * kKinectVfovRad);
  k.cx = 0.5 * k.width - 0.5;
  k.cy = 0.5 * k.height - 0.5;
  return k;
}

inline Eigen::Vector3f back_project(const KinectIntrinsics& k, double col, double row, float z_m) {
  return {static_cast<float>((col - k.cx) / k.fx) * z_m,
          static_cast<float>((row - k.cy) / k.fy) * z_m, z_m};
}

}  // namespace aca
