#include "firmware/control/perception_task.hpp"

#include <span>

#include "firmware/robot/capsules.hpp"

namespace aca {

void PerceptionTask::configure(const RobotModel& robot, const Eigen::Isometry3d& base_from_kinect,
                               perception::Perception& perception,
                               const hal::StopwatchSource* stopwatch) {
  robot_ = &robot;
  perception_ = &perception;
  stopwatch_ = stopwatch;
  base_from_kinect_ = base_from_kinect;
  mailbox_.reset();
  history_.clear();
  frame_time_.reset();
  has_frame_ = false;
  last_frame_sequence_ = 0;
  staged_ = false;
  published_ = taken_ = 0;
  frames_ = frames_with_person_ = 0;
}

bool PerceptionTask::poll(hal::DepthCamera& camera, Publish publish_mode) {
  const hal::DepthFrame* frame = camera.latest();
  if (frame == nullptr || (has_frame_ && frame->sequence == last_frame_sequence_)) return false;
  has_frame_ = true;
  last_frame_sequence_ = frame->sequence;
  if (staged_) publish();  // never drop a staged result for a newer frame
  process(*frame);
  staged_ = true;
  if (publish_mode == Publish::kNow) publish();
  return true;
}

// The arm's capsules at the frame's capture time (the self-filter must remove the arm where the
// camera saw it, not where it is now), then the perception pipeline, into the mailbox's back slot.
void PerceptionTask::process(const hal::DepthFrame& frame) {
  const TimeNs start = stopwatch_->ticks_ns();
  PerceptionMessage& m = mailbox_.back();
  JointVector q_rad = JointVector::Zero();
  m.pose = history_.at(frame.capture_time, q_rad);
  ArmCapsules capsules;
  const int n = m.pose == PoseLookup::kEmpty ? 0 : arm_capsules(*robot_, q_rad, capsules);
  m.result = perception_->process(
      frame, std::span<const Capsule>(capsules.data(), static_cast<std::size_t>(n)),
      base_from_kinect_);
  m.index = published_ + 1;
  ++frames_;
  if (m.result.skeleton.person_detected) ++frames_with_person_;
  m.compute_ns = stopwatch_->ticks_ns() - start;
  frame_time_.add(m.compute_ns);
}

void PerceptionTask::publish() {
  if (!staged_) return;
  staged_ = false;
  ++published_;
  mailbox_.publish();
}

const PerceptionMessage* PerceptionTask::take() {
  const PerceptionMessage* m = mailbox_.acquire();
  if (m == nullptr || m->index == taken_) return nullptr;
  taken_ = m->index;
  return m;
}

}  // namespace aca
