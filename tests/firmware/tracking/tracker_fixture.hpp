#pragma once
// Shared helpers of the tracker tests: a static HumanTracker fed with the synthetic walker.
#include <random>

#include "firmware/common/camera_pose.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "tests/firmware/tracking/synthetic_skeleton.hpp"

namespace aca::test {

inline constexpr TimeNs kFrameNs = 33'333'333;

inline SkeletonMeasurement walker_measurement(int frame, std::mt19937& rng, double noise_m = 0.01) {
  std::normal_distribution<double> n01;
  SkeletonMeasurement m;
  m.time_ns = frame * kFrameNs;
  m.sequence = static_cast<std::uint32_t>(frame);
  m.person_detected = true;
  const auto pose = walker_pose(to_seconds(m.time_ns));
  for (std::size_t i = 0; i < kJointCount; ++i) {
    m.joint_kinect_m[i] = pose[i] + noise_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    m.confidence[i] = 1.0f;
    m.visible[i] = true;
  }
  return m;
}

// Position error of joint i of the estimate (base frame) against the walker's truth at time t.
inline double joint_error(const HumanEstimate& e, const Eigen::Isometry3d& base_from_kinect, int i,
                          TimeNs t) {
  const auto pose = walker_pose(to_seconds(t));
  return (e.joint_base_m[static_cast<std::size_t>(i)] -
          base_from_kinect * pose[static_cast<std::size_t>(i)])
      .norm();
}

inline bool covariance_is_spd(const Eigen::MatrixXd& p) {
  if (!p.allFinite() || (p - p.transpose()).cwiseAbs().maxCoeff() > 1e-9 * p.cwiseAbs().maxCoeff())
    return false;
  return p.llt().info() == Eigen::Success;
}

}  // namespace aca::test
