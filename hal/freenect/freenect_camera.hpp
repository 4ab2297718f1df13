#pragma once
// hal::DepthCamera over libfreenect (Kinect v1), also playing fakenect recordings.
//
// The depth stream runs in FREENECT_DEPTH_11BIT; every raw disparity is converted to depth in mm
// with raw_to_mm (core/kinect_disparity.hpp) through a 2048-entry
// table, 2047 and raw values without a finite depth -> kNoDepth. libfreenect's USB event pump
// (freenect_process_events_timeout, 100 ms) runs on its own thread; its depth callback converts
// straight into the back slot of a lock-free triple buffer (static, no allocation after open),
// and latest() hands the consumer the newest slot without ever blocking.
//
// Status: kNoDevice when open failed, or the pump got an error from libfreenect (device
// unplugged; with fakenect, the end of the recording: Debian's fakenect 0.5.3 returns -1 from
// freenect_process_events when INDEX.txt has no more lines); kStalled when no frame arrived for
// stall_timeout_ns (since the last frame, or since open before the first); else kStreaming.
//
// Only one FreenectCamera may be open at a time (the frame buffers are static, and fakenect's
// state is process-global).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>

#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"

struct _freenect_context;
struct _freenect_device;

namespace aca::hal {

struct FreenectOptions {
  int device_index = 0;
  TimeNs stall_timeout_ns = 200'000'000;  // six frame periods at 30 fps
};

class FreenectCamera final : public DepthCamera {
 public:
  // clock: the clock capture_time and the stall timeout are measured on (the loop's clock).
  explicit FreenectCamera(const Clock& clock) : clock_(clock) {}
  ~FreenectCamera() override;
  FreenectCamera(const FreenectCamera&) = delete;
  FreenectCamera& operator=(const FreenectCamera&) = delete;

  // Opens the device and starts the depth stream and the pump thread. Never blocks on the
  // device; on failure returns false, status() is kNoDevice and error() says why.
  bool open(const FreenectOptions& options);
  void close();

  CameraStatus status() const override;
  const DepthFrame* latest() override;

  const char* error() const { return error_.data(); }
  std::uint32_t frames_received() const { return sequence_.load(std::memory_order_relaxed); }

  // Called from libfreenect's depth callback (pump thread).
  void on_depth(const void* raw);  // raw: 640x480 11-bit values, any alignment

 private:
  bool fail(const char* message);
  void pump();

  const Clock& clock_;
  FreenectOptions options_{};
  _freenect_context* context_ = nullptr;
  _freenect_device* device_ = nullptr;
  std::thread pump_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> device_lost_{false};
  std::atomic<bool> opened_{false};
  std::atomic<std::uint32_t> sequence_{0};
  std::atomic<TimeNs> last_frame_time_{0};
  TimeNs open_time_ = 0;
  std::array<char, 256> error_{};
};

}  // namespace aca::hal
