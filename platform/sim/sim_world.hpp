#pragma once
// The simulated cell: everything outside the controller (humans, drives, cameras), advanced in
// lockstep with the loop and driven by the scenario (including its faults). Ground truth stays
// here; the controller sees the world only through its hal devices.
#include <optional>
#include <vector>

#include "firmware/control/config.hpp"
#include "firmware/robot/kinematics.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/sim/human/human_truth.hpp"
#include "platform/sim/human/truth_body.hpp"
#include "platform/sim/scenario.hpp"
#include "platform/sim/sim_depth_camera.hpp"
#include "platform/sim/sim_drive_set.hpp"
#include "platform/sim/sim_safety_relay.hpp"
#include "platform/sim/sim_skeleton_sensor.hpp"

namespace aca::sim {

// The scenario loader refuses more (scenario.hpp): the cell never drops a person or a fault.
inline constexpr int kMaxHumans = kMaxPeople;
inline constexpr int kMaxFaultsApplied = kMaxScenarioFaults;  // one-shot faults are remembered

// Whether the run's camera is the simulated depth camera (renderer -> perception) rather than the
// skeleton sensor: the scenario's [sensor] camera, else the config's [camera] backend.
bool uses_depth_camera(const Config& config, const Scenario& scenario);

class SimWorld {
 public:
  // epoch: the controller-clock time at which the scenario starts (0 in the lockstep sim; the
  // boot time of the monotonic clock when simulated devices run in real time).
  // q0: where the simulated arm stands at the start.
  void boot(const Config& config, const Scenario& scenario, TimeNs epoch, const JointVector& q0);
  // Advances the cell to controller-clock time t (before the cycle of time t reads its inputs).
  void step_to(TimeNs t);
  // Real time (after boot): the controller's frames reach the drives at the clock's time
  // (SimCanBus::follow_clock); the clock outlives the run.
  void follow_clock(const hal::Clock& clock) { drives_->bus().follow_clock(&clock); }

  hal::SkeletonSensor& skeleton_sensor() { return skeleton_; }
  // The simulated Kinect (uses_depth_camera() runs only; nullptr otherwise): it renders the arm's
  // capsules at the true joint angles, the humans' body cylinders and the default background.
  SimDepthCamera* depth_camera() { return depth_ ? &*depth_ : nullptr; }
  hal::CanPort& can_port() { return drives_->port(); }
  // The safety relay's inputs (wired when inputs.backend = "sim").
  hal::DigitalInput& enabling_input() { return relay_.enabling(); }
  hal::DigitalInput& estop_input() { return relay_.estop(); }
  JointVector true_arm_q() const { return drives_->true_q_rad(); }
  const SimDrive& drive(int joint) const { return drives_->drive(joint); }

  // Ground truth of the last step: every human in the cell, and which one the sensor reports.
  int human_count() const { return human_count_; }
  const HumanTruth& human(int i) const { return humans_[static_cast<std::size_t>(i)]; }
  int observed_human() const { return observed_; }
  // The tracked person's truth when the depth frame captured at capture_ns was taken (frames
  // reach perception a latency later); nullptr when nobody was tracked then or it is too old.
  const HumanTruth* observed_at_capture(TimeNs capture_ns) const;
  // True surface distance between the arm at q and the nearest human in the cell now (the
  // cell's own bodies, truth_body.hpp, and its own arm, truth_arm.hpp: neither the controller's
  // cylinders nor its capsules); negative when they overlap, +inf when nobody is there.
  double true_separation(const JointVector& q_rad) const;

 private:
  void apply_faults(TimeNs t);
  void apply_relay_faults(TimeNs t);
  void update_humans(double t_s);
  void render_depth(TimeNs t);

  const Config* config_ = nullptr;
  const Scenario* scenario_ = nullptr;
  TimeNs epoch_ = 0;
  SimSkeletonSensor skeleton_;
  SimSafetyRelay relay_;
  std::optional<SimDriveSet> drives_;  // in place: no heap
  std::array<bool, kMaxFaultsApplied> fault_applied_{};
  std::array<HumanTruth, kMaxHumans> humans_{};
  std::array<HumanBuild, kMaxHumans> builds_{};  // each person's, fixed at boot
  std::array<TruthBody, kMaxHumans> bodies_{};   // each present person's body, this step
  int human_count_ = 0;
  int observed_ = -1;                    // the person the skeleton sensor tracks
  int second_ = -1;                      // and the one it reports untracked
  RobotModel robot_{RobotConfig{}};      // the true arm (truth_arm.hpp): renderer and truth
  std::optional<SimDepthCamera> depth_;  // in place: no heap
  std::array<Capsule, kMaxArmCapsules + kMaxHumans * kTruthBodyParts> scene_capsules_{};
  struct CaptureTruth {
    TimeNs capture_ns = -1;
    bool observed = false;
    HumanTruth truth;
  };
  // One per depth frame still in flight or being processed.
  std::array<CaptureTruth, SimDepthCamera::kMaxInFlight + 4> capture_truth_{};
  std::size_t next_capture_truth_ = 0;
};

}  // namespace aca::sim
