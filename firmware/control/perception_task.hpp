#pragma once
// Depth perception off the control thread (docs/ARCHITECTURE.md, Threads). The perception task
// takes each new depth frame, the arm's pose at the frame's capture time (from the JointHistory
// the control cycle writes), runs firmware/perception and publishes the result through a
// latest-wins triple buffer. The control cycle only reads that mailbox, so a frame's 1-3 ms of
// perception never lands in a 4 ms control cycle.
//
//   control thread, boot:  task.configure(robot, base_from_kinect, perception, stopwatch)
//   control thread, cycle: task.history().push(now, q_meas);  m = task.take();  (new or null)
//                          after the tracker's step: task.publish_track(estimate)
//   perception thread:     while (running) if (!task.poll(camera)) sleep(~1 ms);
//   lockstep sim:          after a cycle task.poll(camera, kStage); task.publish() when the
//                          modelled latency has passed (platform/sim/sim_runner.cpp)
//
// Exactly one thread polls (it is the camera's only consumer and the mailbox's only producer)
// and one thread takes. Nothing allocates; the task is big (the mailbox holds three results and
// the frame-time histogram is 160 KB): it lives in ControlStorage.
#include <cstdint>

#include "core/time.hpp"
#include "core/triple_buffer.hpp"
#include "firmware/control/cycle_timing.hpp"
#include "firmware/control/joint_history.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/robot/kinematics.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"

namespace aca {

// One processed frame, as the control cycle receives it.
struct PerceptionMessage {
  std::uint64_t index = 0;               // 1 for the first message published, +1 each
  perception::PerceptionResult result;   // result.skeleton.time_ns: the frame's capture time
  PoseLookup pose = PoseLookup::kEmpty;  // how the arm's pose at capture time was found
  TimeNs compute_ns = 0;                 // the task's time on this frame (never a decision input)
};

// The tracker's estimate as the task needs it for the model fit's start (base frame).
struct TrackSnapshot {
  bool tracked = false;
  TimeNs time_ns = 0;
  std::array<Eigen::Vector3d, kJointCount> joint_base_m{};
  std::array<Eigen::Vector3d, kJointCount> velocity_base_mps{};
};
// Both tracks' (track slot k = perception's slot k = the loop's tracker k), published together.
using TrackSnapshots = std::array<TrackSnapshot, kMaxTrackedPeople>;

enum class Publish : std::uint8_t {
  kNow,    // the result is visible to the next take() (a perception thread)
  kStage,  // held until publish() (the lockstep sim's modelled latency)
};

class PerceptionTask {
 public:
  // Boot, before the producer starts. robot and perception must outlive the run.
  void configure(const RobotModel& robot, const Eigen::Isometry3d& base_from_kinect,
                 perception::Perception& perception, const hal::StopwatchSource* stopwatch);

  // Producer side. Processes the camera's newest frame when it is new; false when there was none.
  bool poll(hal::DepthCamera& camera, Publish publish = Publish::kNow);
  // A staged result, if any, becomes visible.
  void publish();
  bool staged() const { return staged_; }
  const PerceptionMessage& staged_message() const { return mailbox_.back(); }

  // Consumer side: the newest message when it is newer than the last one taken, else nullptr.
  const PerceptionMessage* take();
  JointHistory& history() { return history_; }
  // The trackers' newest estimates for the next frames' model fit (latest wins, never waits);
  // publish_track: the first track alone (the second none).
  void publish_tracks(const HumanEstimate& first, const HumanEstimate* second);
  void publish_track(const HumanEstimate& estimate) { publish_tracks(estimate, nullptr); }
  // Producer side (process() calls it per frame): the newest track `slot` extrapolated to
  // capture_time in the Kinect frame; nullptr when there is none.
  const perception::SkeletonPrior* prior_at(TimeNs capture_time, int slot = 0);

  // Figures of the run (read after the producer stopped, or from the producer's thread).
  const CycleHistogram& frame_time() const { return frame_time_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t frames_with_person() const { return frames_with_person_; }
  // Frames of each verdict (perception::FrameVerdict) since boot; all zero when unconfigured.
  perception::VerdictCounts verdict_counts() const {
    return perception_ != nullptr ? perception_->result().verdict_counts
                                  : perception::VerdictCounts{};
  }

 private:
  void process(const hal::DepthFrame& frame);

  const RobotModel* robot_ = nullptr;
  perception::Perception* perception_ = nullptr;
  const hal::StopwatchSource* stopwatch_ = nullptr;
  Eigen::Isometry3d base_from_kinect_ = Eigen::Isometry3d::Identity();
  TripleBuffer<PerceptionMessage> mailbox_;
  JointHistory history_;
  TripleBuffer<TrackSnapshots> track_;  // control thread -> task
  CycleHistogram frame_time_;
  // Producer-owned.
  bool has_frame_ = false;
  std::uint32_t last_frame_sequence_ = 0;
  bool staged_ = false;
  std::uint64_t published_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t frames_with_person_ = 0;
  std::array<perception::SkeletonPrior, kMaxTrackedPeople> prior_;
  // Consumer-owned.
  std::uint64_t taken_ = 0;
};

}  // namespace aca
