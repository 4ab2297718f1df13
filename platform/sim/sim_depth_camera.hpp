#pragma once
// The simulated Kinect as a hal::DepthCamera backend. The simulation owns the clock: once per
// step it calls render_if_due(now, scene); every 1/30 s of simulated time that renders a new
// 640x480 frame of the scene as it is now (capture_time = now, sequence + 1). The frame reaches
// the host an end-to-end latency later (sensor_latency.hpp: drawn per frame from the seed, in
// capture order); from then on the firmware's next latest() call hands it out, newest first, and
// the frame latest() returned stays untouched until the next latest().
//
// Faults (set_fault, any time):
//   kDropout  no new frames; latest() keeps returning the last one (same sequence); status()
//             becomes kStalled once no frame has arrived for kStallAfter.
//   kFrozen   frames keep coming on time with new sequence numbers and capture times, but the
//             depth content is a byte copy of the last good frame: a stuck stream that only the
//             content can reveal (the firmware must not trust sequence numbers alone).
//   kNoDevice the camera is gone: no new frames, status() is kNoDevice at once.
//   kBlank    frames keep coming on time, every reading missing (a covered lens, a dead emitter).
// Clearing the fault resumes rendering at the next due time; frames already in flight still
// arrive.
// Optionally every frame is also written to a fakenect recording as it arrives (set_recorder).
// At 320x240 the renderer draws a quarter of the rays and each reading fills its 2x2 block of the
// 640x480 frame (the frame format the firmware and fakenect know); the block's centre lies half a
// 640 pixel off the pixel that stands for it, 1-4 mm at 0.8-4 m.
// All buffers are members (about 10 MB: the frames in flight): create it once at boot.
#include <array>
#include <cstdint>

#include "hal/depth_camera.hpp"
#include "platform/sim/kinect/kinect_renderer.hpp"
#include "platform/sim/sensor_latency.hpp"

namespace aca::sim {

class FakenectWriter;

enum class CameraFault : std::uint8_t { kNone, kDropout, kFrozen, kNoDevice, kBlank };

class SimDepthCamera final : public hal::DepthCamera {
 public:
  static constexpr TimeNs kFramePeriod = 1'000'000'000 / 30;  // 33.33 ms (rounded down)
  static constexpr TimeNs kStallAfter = 3 * kFramePeriod;     // three missed frames
  // Latency up to SensorSpec's limits (300 ms + 3 x 30 ms) keeps this many frames in flight.
  static constexpr int kMaxInFlight = 14;

  SimDepthCamera(const KinectBackground& background, const Eigen::Isometry3d& base_from_kinect,
                 std::uint64_t seed, KinectResolution resolution = KinectResolution::k640x480,
                 const LatencySpec& latency = {});

  // Renders a frame when one is due at `now` (the first call renders at once). Returns whether a
  // new frame was produced.
  bool render_if_due(TimeNs now, const KinectScene& scene);

  void set_fault(CameraFault fault) { fault_ = fault; }
  CameraFault fault() const { return fault_; }
  void set_recorder(FakenectWriter* recorder) { recorder_ = recorder; }
  KinectRenderer& renderer() { return renderer_; }

  hal::CameraStatus status() const override;
  const hal::DepthFrame* latest() override;

 private:
  static constexpr int kSlots = kMaxInFlight + 2;  // + the newest arrived + the one handed out

  int free_slot() const;
  void capture(TimeNs now, const KinectScene& scene);
  void deliver(TimeNs now);
  void render_into(const KinectScene& scene, hal::DepthFrame& frame);

  KinectRenderer renderer_;
  CameraFault fault_ = CameraFault::kNone;
  FakenectWriter* recorder_ = nullptr;
  DeliveryDelay delay_;
  TimeNs delay_max_ns_ = 0;
  FramesInFlight<int, kMaxInFlight> in_flight_;  // slots, oldest capture first
  std::array<hal::DepthFrame, kSlots> frames_{};
  int front_ = -1;          // the slot latest() handed out
  int arrived_ = -1;        // the newest slot that has arrived and is not handed out yet
  int last_captured_ = -1;  // what a frozen stream repeats
  std::uint32_t next_sequence_ = 0;
  std::int64_t frame_index_ = 0;  // frames due so far; the next is due at start_ + index * period
  TimeNs start_ = 0;
  bool started_ = false;
  TimeNs now_ = 0;
  TimeNs last_arrival_ = 0;
};

}  // namespace aca::sim
