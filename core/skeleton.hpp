#pragma once
// The paper's 15-joint skeleton (Du et al. 2018, Fig. 2) and the measurement that perception (or
// the simulated skeleton sensor) hands to the tracker. Joint numbers in the paper are 1-based;
// here they are 0-based indices into the same order.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace aca {

inline constexpr int kJointCount = 15;

enum class Joint : std::uint8_t {
  kHead = 0,
  kShoulderCenter,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kHipCenter,
  kRightHip,
  kRightKnee,
  kRightFoot,
  kLeftHip,
  kLeftKnee,
  kLeftFoot,
};

constexpr int index(Joint j) {
  return static_cast<int>(j);
}

// Parent of every joint in the kinematic tree; the head (the paper's joint 1) is the root.
inline constexpr std::array<std::int8_t, kJointCount> kJointParent = {
    -1,  // head
    0,   // shoulder centre <- head
    1,   // right shoulder <- shoulder centre
    2,   // right elbow
    3,   // right wrist
    1,   // left shoulder <- shoulder centre
    5,   // left elbow
    6,   // left wrist
    1,   // hip centre <- shoulder centre
    8,   // right hip <- hip centre
    9,   // right knee
    10,  // right foot
    8,   // left hip <- hip centre
    12,  // left knee
    13,  // left foot
};

inline constexpr std::array<const char*, kJointCount> kJointName = {
    "head",       "shoulder_center", "r_shoulder", "r_elbow",    "r_wrist",
    "l_shoulder", "l_elbow",         "l_wrist",    "hip_center", "r_hip",
    "r_knee",     "r_foot",          "l_hip",      "l_knee",     "l_foot",
};

// The Kinect v1 SDK reports up to six players (NUI_SKELETON_COUNT), two of them with full
// skeletons (NUI_SKELETON_MAX_TRACKED_COUNT): the other four come as position-only players.
inline constexpr int kMaxPositionOnlyPlayers = 4;
// People with a track of their own (a UKF each in the control loop, a track slot each in depth
// perception), as the SDK's two skeletons. Everyone beyond is an untracked obstacle.
inline constexpr int kMaxTrackedPeople = 2;

// One skeleton observation in the Kinect frame: the camera's optical frame, right-handed, x right,
// y down, z forward along the optical axis, metres (firmware/common/camera_pose.hpp). Joints with
// visible[i] == false carry no information and must be ignored.
struct SkeletonMeasurement {
  TimeNs time_ns = 0;          // capture time of the depth frame it came from
  std::uint32_t sequence = 0;  // increments for every new measurement
  bool person_detected = false;
  std::array<Eigen::Vector3d, kJointCount> joint_kinect_m{};
  std::array<float, kJointCount> confidence{};  // 0..1
  std::array<bool, kJointCount> visible{};
  // A second person in view (the Kinect SDK tracks two skeletons, each under its own track id:
  // this is the second id's). The control loop's second tracker fuses it; while that track is
  // not up, the nearest point of its body counts for safety at the worst-case human speed.
  bool other_detected = false;
  std::array<Eigen::Vector3d, kJointCount> other_joint_kinect_m{};
  std::array<bool, kJointCount> other_visible{};
  // Everyone else in view as the SDK reports them beyond its two skeletons: position-only
  // players (NUI_SKELETON_POSITION_ONLY), one centre position each, no joints. Never tracked:
  // each counts for safety as a body-sized cylinder around it at the worst-case human speed.
  int position_only_count = 0;
  std::array<Eigen::Vector3d, kMaxPositionOnlyPlayers> position_only_kinect_m{};
};

}  // namespace aca
