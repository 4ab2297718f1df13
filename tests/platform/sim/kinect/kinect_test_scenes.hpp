#pragma once
// Camera set-ups shared by the kinect_sim tests.
#include <memory>
#include <vector>

#include "firmware/common/camera_pose.hpp"
#include "hal/depth_camera.hpp"
#include "platform/sim/kinect/kinect_renderer.hpp"

namespace aca::sim::test {

// A camera at (0, 0, 1) looking along base +x, upright: Kinect z = base x, x = -base y,
// y = -base z.
inline Eigen::Isometry3d camera_along_x() {
  CameraMount mount;
  mount.position_base_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  mount.roll_rad = mount.pitch_rad = mount.yaw_rad = 0.0;
  return base_from_kinect(mount);
}

// Only a wall facing the camera at base x = distance_m (or nothing when distance_m <= 0).
inline KinectBackground wall_at(double distance_m) {
  KinectBackground bg;
  if (distance_m > 0.0) {
    bg.planes[0] = {Eigen::Vector3d(distance_m, 0.0, 0.0), -Eigen::Vector3d::UnitX()};
    bg.plane_count = 1;
  }
  return bg;
}

inline std::unique_ptr<KinectRenderer> make_renderer(
    const KinectBackground& bg, std::uint64_t seed = 1,
    KinectResolution resolution = KinectResolution::k640x480) {
  return std::make_unique<KinectRenderer>(resolution, bg, camera_along_x(), seed);
}

// Point of the Kinect frame -> base frame for camera_along_x().
inline Eigen::Vector3d base_point(double x_kinect, double y_kinect, double z_kinect) {
  return camera_along_x() * Eigen::Vector3d(x_kinect, y_kinect, z_kinect);
}

inline Capsule sphere_at_kinect(double x, double y, double z, double radius_m) {
  const Eigen::Vector3d c = base_point(x, y, z);
  return Capsule{c, c, radius_m};
}

}  // namespace aca::sim::test
