#pragma once
// A depth camera whose frames come from a device that is stepped on another thread: the box
// runner's simulated Kinect (sim_depth), which renders in the world's step on the control thread,
// while the perception thread consumes frames. forward() copies each new frame into a lock-free
// triple buffer (static, no allocation) and mirrors the source's status; latest() and status()
// are then safe to call from the perception and control threads.
#include <atomic>
#include <cstdint>

#include "hal/depth_camera.hpp"

namespace aca::box {

class DepthRelay final : public hal::DepthCamera {
 public:
  // Only while neither side runs. One relay per process (its frames are static).
  void reset();
  // Producer thread: the source's status, and its newest frame when new.
  void forward(hal::DepthCamera& source);

  hal::CameraStatus status() const override { return status_.load(std::memory_order_acquire); }
  const hal::DepthFrame* latest() override;

 private:
  std::atomic<hal::CameraStatus> status_{hal::CameraStatus::kNoDevice};
  bool has_frame_ = false;
  std::uint32_t last_sequence_ = 0;
};

}  // namespace aca::box
