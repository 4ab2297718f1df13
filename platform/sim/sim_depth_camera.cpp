#include "platform/sim/sim_depth_camera.hpp"

#include "platform/sim/kinect/fakenect_writer.hpp"

namespace aca::sim {

SimDepthCamera::SimDepthCamera(const KinectBackground& background,
                               const Eigen::Isometry3d& base_from_kinect, std::uint64_t seed,
                               KinectResolution resolution, const LatencySpec& latency)
    : renderer_(resolution, background, base_from_kinect, seed) {
  delay_.reset(seed ^ 0x6465707468ull, latency);  // its own stream: the noise stays as it was
  delay_max_ns_ = latency.max_ns();
}

void SimDepthCamera::render_into(const KinectScene& scene, hal::DepthFrame& frame) {
  renderer_.render(scene, frame.depth_mm, hal::kDepthWidth / renderer_.intrinsics().width);
}

bool SimDepthCamera::render_if_due(TimeNs now, const KinectScene& scene) {
  now_ = now;
  if (!started_) {
    started_ = true;
    start_ = now;
    // The stall timer starts when the first frame can arrive at the latest.
    last_arrival_ = now + delay_max_ns_;
  }
  // Due times are start + k / 30 s computed from the frame count, so they never drift.
  const auto due = [this](std::int64_t k) { return start_ + k * 1'000'000'000 / 30; };
  bool captured = false;
  if (now >= due(frame_index_)) {
    while (due(frame_index_ + 1) <= now) ++frame_index_;  // a long step skips frames, as a sensor
    ++frame_index_;
    if (fault_ != CameraFault::kDropout && fault_ != CameraFault::kNoDevice) {
      capture(now, scene);
      captured = true;
    }
  }
  deliver(now);
  return captured;
}

int SimDepthCamera::free_slot() const {
  std::array<bool, kSlots> used{};
  if (front_ >= 0) used[static_cast<std::size_t>(front_)] = true;
  if (arrived_ >= 0) used[static_cast<std::size_t>(arrived_)] = true;
  in_flight_.for_each([&used](int slot) { used[static_cast<std::size_t>(slot)] = true; });
  for (int i = 0; i < kSlots; ++i) {
    if (!used[static_cast<std::size_t>(i)]) return i;
  }
  return -1;  // cannot happen: kSlots covers every slot in use
}

void SimDepthCamera::capture(TimeNs now, const KinectScene& scene) {
  if (in_flight_.full()) return;  // latency beyond the limits: the frame is lost
  const int slot = free_slot();
  hal::DepthFrame& frame = frames_[static_cast<std::size_t>(slot)];
  if (fault_ == CameraFault::kBlank) {
    frame.depth_mm.fill(hal::kNoDepth);
  } else if (fault_ == CameraFault::kFrozen && last_captured_ >= 0) {
    frame.depth_mm = frames_[static_cast<std::size_t>(last_captured_)].depth_mm;
  } else {
    render_into(scene, frame);
  }
  frame.capture_time = now;
  frame.sequence = next_sequence_++;
  last_captured_ = slot;
  in_flight_.push(slot, delay_.available_at(now));
}

// Frames whose latency has passed: the newest waits for latest(); an older one not yet handed
// out is superseded, as a latest-wins driver buffer does.
void SimDepthCamera::deliver(TimeNs now) {
  int slot = -1;
  while (in_flight_.pop_arrived(now, slot)) {
    arrived_ = slot;
    last_arrival_ = now;
    if (recorder_ != nullptr) recorder_->write(frames_[static_cast<std::size_t>(slot)]);
  }
}

hal::CameraStatus SimDepthCamera::status() const {
  if (fault_ == CameraFault::kNoDevice) return hal::CameraStatus::kNoDevice;
  if (now_ - last_arrival_ > kStallAfter) return hal::CameraStatus::kStalled;
  return hal::CameraStatus::kStreaming;
}

const hal::DepthFrame* SimDepthCamera::latest() {
  if (arrived_ >= 0) {
    front_ = arrived_;
    arrived_ = -1;
  }
  return front_ >= 0 ? &frames_[static_cast<std::size_t>(front_)] : nullptr;
}

}  // namespace aca::sim
