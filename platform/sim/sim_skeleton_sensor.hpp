#pragma once
// The simulated skeleton sensor: a camera backend that delivers 15-joint skeletons directly, at
// the Kinect's 30 Hz, from a simulated human's true joints. It sees what a Kinect would: joints
// inside the 57 x 43 degree field of view and the 0.8-4 m range, with the Kinect's depth noise
// along the optical axis (sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2 / m^2, Nguyen et al. 2012) and
// an isotropic skeleton-fit jitter, random frame and joint dropouts. Each skeleton reaches the
// host an end-to-end latency after its capture (sensor_latency.hpp; the SDK's skeleton is
// slower than the raw depth stream), stamped with its capture time. Tests of tracking and
// decision use it to take perception out of the loop. Like the Kinect v1 SDK it reports two
// skeletons (the tracked person and one more) and everyone else as position-only players.
// Scenario faults: dropout, frozen frames, NaN joint.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>

#include "hal/skeleton_sensor.hpp"
#include "platform/sim/human/human_truth.hpp"
#include "platform/sim/scenario.hpp"
#include "platform/sim/sensor_latency.hpp"

namespace aca::sim {

// Whether a point in the Kinect's frame (z forward, x right, y down) is inside its 57 x 43 degree
// field of view and its 0.8-4 m range: the joints the simulated sensor sees (and where the
// suite's scripts put a person who is to be seen).
bool in_kinect_view(const Eigen::Vector3d& p_kinect_m);

class SimSkeletonSensor final : public hal::SkeletonSensor {
 public:
  static constexpr TimeNs kFramePeriod = kNsPerS / 30;
  static constexpr int kMinVisibleJoints = 6;  // fewer: no person detected

  // Latency up to SensorSpec's limits (300 ms + 3 x 30 ms) keeps this many skeletons in flight.
  static constexpr int kMaxInFlight = 14;

  // first_frame: the time of the first capture. kinect_from_base: the camera's true pose.
  void reset(std::uint64_t seed, TimeNs first_frame = 0, const SensorSpec& spec = {},
             const Eigen::Isometry3d& kinect_from_base = Eigen::Isometry3d::Identity());
  // Captures a measurement when one is due at time t, and delivers those whose latency has
  // passed by t. truth == nullptr: nobody in the cell; other: a second person, reported as the
  // measurement's untracked skeleton (as the Kinect SDK tracks two); position_only: everyone
  // else, each reported as a position-only player (his hip centre, with the joints' noise, when
  // it is in view; as the SDK, at most kMaxPositionOnlyPlayers).
  void step_to(TimeNs t, const HumanTruth* truth, const HumanTruth* other = nullptr,
               std::span<const HumanTruth* const> position_only = {});
  bool latest(SkeletonMeasurement& out) override;

  void set_dropout(bool on) { dropout_ = on; }
  void set_frozen(bool on) { frozen_ = on; }
  void set_nan_joint(int joint) { nan_joint_ = joint; }  // -1 = none

 private:
  double uniform();
  double gaussian();
  // One person's noisy joints in the Kinect frame; returns how many are visible.
  int observe(const HumanTruth& truth, std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
              std::array<bool, kJointCount>& visible);
  // One noisy position in the Kinect frame (the joints' noise model); false when out of view.
  bool observe_position(const Eigen::Vector3d& p_base_m, Eigen::Vector3d& p_kinect_m);
  void observe_position_only(std::span<const HumanTruth* const> people, SkeletonMeasurement& m);
  void capture(TimeNs capture_time, const HumanTruth* truth, const HumanTruth* other,
               std::span<const HumanTruth* const> position_only);

  SensorSpec spec_;
  Eigen::Isometry3d kinect_from_base_ = Eigen::Isometry3d::Identity();
  SkeletonMeasurement latest_;  // the newest delivered
  bool has_latest_ = false;
  SkeletonMeasurement last_captured_;  // what a frozen stream repeats
  bool has_captured_ = false;
  DeliveryDelay delay_;
  FramesInFlight<SkeletonMeasurement, kMaxInFlight> in_flight_;
  TimeNs next_frame_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t rng_ = 1;
  bool dropout_ = false;
  bool frozen_ = false;
  int nan_joint_ = -1;
};

}  // namespace aca::sim
