#pragma once
// Estimates where the Kinect is (base_from_kinect) from depth frames of the arm at known joint
// angles. The paper calibrates with a board; an arm that can be driven to known poses is a
// calibration object that is always in the cell, with a model (its capsules) already in the
// firmware. Offline tool code (host, heap allowed); docs/perception.md, "Calibration".
//
// Method: the background is the farthest reading of each pixel over the views (the arm hides a
// pixel in some views only); the arm's points are the readings well in front of it. Starting from
// the configured pose, Gauss-Newton on the six pose parameters minimises the (Huber-weighted)
// distances of those points, moved to the base frame, to the surface of the arm's capsules at each
// view's joint angles (point-to-surface ICP). Points farther than a shrinking gate from every
// capsule are left out. Needs views that move the arm across the image: a link that never moves
// (the base) is background in every view.
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/arm.hpp"
#include "firmware/robot/kinematics.hpp"

namespace aca::calibration {

struct CalibrationView {
  std::vector<std::uint16_t> depth_mm;  // 640x480, row-major, 0 = no reading
  JointVector q_rad = JointVector::Zero();
};

struct CalibrationOptions {
  double foreground_m = 0.06;  // a reading this much nearer than the background is the arm
  int pixel_stride = 3;        // every n-th pixel of every n-th row
  int iterations = 30;
  double huber_m = 0.01;       // residuals beyond it weigh linearly
  double gate_start_m = 0.25;  // points farther from every capsule are left out ...
  double gate_end_m = 0.05;    // ... the gate shrinks to this over the first half
};

struct CalibrationResult {
  bool ok = false;
  std::string error;
  Eigen::Isometry3d base_from_kinect = Eigen::Isometry3d::Identity();
  double rms_m = 0.0;  // of the points inside the final gate
  int points = 0;      // arm points found over all views
  int inliers = 0;     // inside the final gate
  int iterations = 0;
};

CalibrationResult calibrate_kinect_extrinsics(const RobotModel& robot,
                                              std::span<const CalibrationView> views,
                                              const Eigen::Isometry3d& initial_base_from_kinect,
                                              const CalibrationOptions& options = {});

}  // namespace aca::calibration
