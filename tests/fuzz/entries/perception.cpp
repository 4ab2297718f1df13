// The depth pipeline on arbitrary frames: the input's first byte sets the background learning
// length (1 or 2 frames), the prior and the model fit; the rest, repeated as needed, is the
// frames' depth in mm (little-endian 16-bit); two frames are processed after learning. Every
// output stays finite and within the sensor's reach.
#include <cmath>

#include "firmware/common/camera_pose.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/robot/capsules.hpp"
#include "firmware/robot/kinematics.hpp"
#include "tests/fuzz/fuzz_entries.hpp"

namespace aca::fuzz {
namespace {

// The largest depth a 16-bit mm reading holds, 65.535 m, is 80 m from the camera at the corner of
// the 57 x 43 degree view; a margin for the body model. (70 m was too tight: fuzzing found a
// "person" fitted at 65 m depth, 26 m up.)
constexpr double kReachM = 100.0;

perception::Perception g_perception;  // ~3 MB: static, as in the firmware
hal::DepthFrame g_frame;

bool within_reach(const Eigen::Vector3d& p) {
  return p.allFinite() && p.norm() <= kReachM;
}

void require_in_range(const perception::PerceptionResult& r) {
  constexpr int kCells = 320 * 240;
  require(r.valid_cells >= 0 && r.valid_cells <= kCells, "valid cells in range");
  require(r.foreground_cells >= 0 && r.foreground_cells <= kCells, "foreground cells in range");
  require(r.robot_cells >= 0 && r.robot_cells <= kCells, "robot cells in range");
  require(r.candidates >= 0 && r.tracked >= -1 && r.tracked < std::max(r.candidates, 1),
          "candidates in range");
  if (r.has_nearest) {
    require(std::isfinite(r.nearest_m) && r.nearest_m >= 0.0 && r.nearest_m <= kReachM,
            "nearest distance finite, in range");
    require(within_reach(r.nearest_kinect_m), "nearest point finite, in range");
  }
  const auto check = [&](const perception::NearestPoint& p) {
    if (!p.valid) return;
    require(std::isfinite(p.distance_m) && p.distance_m >= 0.0, "nearest distances finite");
    require(within_reach(p.p_kinect_m), "nearest points in range");
  };
  check(r.tracked_nearest);
  require(r.untracked_nearest.size() >= 0 &&
              r.untracked_nearest.size() <= r.untracked_nearest.capacity(),
          "untracked slots in range");
  for (const perception::NearestPoint& p : r.untracked_nearest) {
    require(p.valid, "every untracked slot holds a point");
    check(p);
  }
  if (r.skeleton.person_detected) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      require(within_reach(r.skeleton.joint_kinect_m[i]), "skeleton joints finite, in range");
      require(r.skeleton.confidence[i] >= 0.0f && r.skeleton.confidence[i] <= 1.0f,
              "confidence within 0-1");
    }
  }
}

}  // namespace

int perception(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  static const Eigen::Isometry3d kBaseFromKinect = base_from_kinect(CameraMount{});
  static const RobotModel kModel{RobotConfig{}};
  static ArmCapsules capsules{};
  static const int kCapsules = arm_capsules(kModel, RobotConfig{}.home_q_rad, capsules);
  const std::uint8_t flags = data[0];
  perception::PerceptionConfig config;
  config.learn_frames = 1 + (flags & 1);  // few frames an input: each costs 60 ms instrumented
  config.model_fit = (flags & 4) != 0;
  config.up_kinect =
      (kBaseFromKinect.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
  g_perception.configure(config);
  perception::SkeletonPrior prior;
  const std::uint8_t* depth = data + 1;
  const std::size_t bytes = size - 1;
  std::size_t at = 0;
  const int frames = config.learn_frames + 2;
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < hal::kDepthPixels; ++i, at += 2) {
      g_frame.depth_mm[static_cast<std::size_t>(i)] =
          static_cast<std::uint16_t>(depth[at % bytes] | depth[(at + 1) % bytes] << 8);
    }
    ++g_frame.sequence;
    g_frame.capture_time += 33'333'333;
    // After a detection, its own skeleton as the next frame's prior (the tracker's role).
    const perception::PerceptionResult& r = g_perception.process(
        g_frame, std::span<const Capsule>(capsules.data(), static_cast<std::size_t>(kCapsules)),
        kBaseFromKinect, (flags & 8) != 0 && prior.valid ? &prior : nullptr);
    require_in_range(r);
    prior.valid = r.skeleton.person_detected;
    prior.joint_kinect_m = r.skeleton.joint_kinect_m;
  }
  return 0;
}

}  // namespace aca::fuzz
