#include "firmware/control/perception_task.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "firmware/robot/capsules.hpp"

namespace aca {

namespace {
// A track older (or newer) than this at a frame's capture time is no start for the fit; within
// it the joints are extrapolated at constant velocity for at most kMaxExtrapolationS (human
// motion reverses within a few hundred ms: the tracker's own predictions decay at 0.1 s).
constexpr double kMaxTrackAgeS = 0.2;
constexpr double kMaxExtrapolationS = 0.1;
}  // namespace

void PerceptionTask::configure(const RobotModel& robot, const Eigen::Isometry3d& base_from_kinect,
                               perception::Perception& perception,
                               const hal::StopwatchSource* stopwatch) {
  robot_ = &robot;
  perception_ = &perception;
  stopwatch_ = stopwatch;
  base_from_kinect_ = base_from_kinect;
  mailbox_.reset();
  history_.clear();
  track_.reset();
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
      base_from_kinect_, prior_at(frame.capture_time, 0), prior_at(frame.capture_time, 1));
  m.index = published_ + 1;
  ++frames_;
  if (m.result.skeleton.person_detected) ++frames_with_person_;
  m.compute_ns = stopwatch_->ticks_ns() - start;
  frame_time_.add(m.compute_ns);
}

const perception::SkeletonPrior* PerceptionTask::prior_at(TimeNs capture_time, int slot) {
  const TrackSnapshots* tracks = track_.acquire();
  perception::SkeletonPrior& prior = prior_[static_cast<std::size_t>(slot)];
  prior.valid = false;
  if (tracks == nullptr) return nullptr;
  const TrackSnapshot* track = &(*tracks)[static_cast<std::size_t>(slot)];
  if (!track->tracked) return nullptr;
  const double age_s = to_seconds(capture_time - track->time_ns);
  if (std::abs(age_s) > kMaxTrackAgeS) return nullptr;
  const double dt_s = std::clamp(age_s, -kMaxExtrapolationS, kMaxExtrapolationS);
  const Eigen::Isometry3d kinect_from_base = base_from_kinect_.inverse();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    prior.joint_kinect_m[j] =
        kinect_from_base * (track->joint_base_m[j] + dt_s * track->velocity_base_mps[j]);
  }
  prior.valid = true;
  return &prior;
}

void PerceptionTask::publish_tracks(const HumanEstimate& first, const HumanEstimate* second) {
  TrackSnapshots& tracks = track_.back();
  const std::array<const HumanEstimate*, kMaxTrackedPeople> estimates = {&first, second};
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    TrackSnapshot& s = tracks[k];
    const HumanEstimate* e = estimates[k];
    s.tracked = e != nullptr && e->tracked;
    if (!s.tracked) continue;
    s.time_ns = e->time_ns;
    s.joint_base_m = e->joint_base_m;
    s.velocity_base_mps = e->velocity_base_mps;
  }
  track_.publish();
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
