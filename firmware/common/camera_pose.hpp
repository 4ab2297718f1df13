#pragma once
// Pose of the Kinect in the robot base frame.
//
// Frames: "base" is the robot base (z up, x forward). "kinect" is the camera's optical frame
// (x right, y down, z along the optical axis). The installer states the camera's position in the
// base frame and its roll/pitch/yaw: with all three zero the camera looks along base +x, upright;
// yaw turns it about base z, a positive pitch tilts it down, roll turns it about its optical axis.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace aca {

struct CameraMount {
  Eigen::Vector3d position_base_m{2.1, 1.6, 1.6};
  // Radians, applied as R = Rz(yaw) * Ry(pitch) * Rx(roll). Default: looking at the robot from
  // the paper's mounting point (2.1 m and 1.6 m horizontal offsets, 1.6 m high).
  double roll_rad = 0.0;
  double pitch_rad = 0.3614;
  double yaw_rad = -2.4904;
};

// The optical frame (x right, y down, z forward) in the camera body frame (x forward, z up).
inline Eigen::Matrix3d body_from_optical() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return r;
}

// base_T_kinect: maps a point in the Kinect frame to the base frame.
inline Eigen::Isometry3d base_from_kinect(const CameraMount& mount) {
  const Eigen::Matrix3d base_from_body =
      (Eigen::AngleAxisd(mount.yaw_rad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(mount.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(mount.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = base_from_body * body_from_optical();
  pose.translation() = mount.position_base_m;
  return pose;
}

// The inverse: the mount (Z-Y-X angles) of a Kinect pose, e.g. one found by calibration.
inline CameraMount camera_mount(const Eigen::Isometry3d& base_from_kinect_pose) {
  const Eigen::Matrix3d r = base_from_kinect_pose.linear() * body_from_optical().transpose();
  CameraMount m;
  m.position_base_m = base_from_kinect_pose.translation();
  m.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  m.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  m.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return m;
}

}  // namespace aca
