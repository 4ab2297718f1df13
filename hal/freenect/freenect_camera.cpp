#include "hal/freenect/freenect_camera.hpp"

#include <libfreenect.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/rt_state.hpp"
#include "core/kinect_disparity.hpp"
#include "hal/freenect/fakenect_recording.hpp"
#include "core/triple_buffer.hpp"

namespace aca::hal {
namespace {

constexpr int kRawValues = 2048;
// libusb's LIBUSB_ERROR_INTERRUPTED (a signal during the poll): transient, not a lost device.
constexpr int kUsbInterrupted = -10;
constexpr long kPumpTimeoutUs = 100'000;  // lets the pump see stop_ within 100 ms

ACA_RT_STATE TripleBuffer<DepthFrame> g_frames;
ACA_RT_STATE std::array<std::uint16_t, kRawValues> g_raw_to_mm;
std::atomic<bool> g_in_use{false};

void fill_raw_table() {
  for (int raw = 0; raw < kRawValues; ++raw) {
    const double mm = raw_to_mm(static_cast<std::uint16_t>(raw));
    // Depths beyond what 16 bits hold (raw values near the model's pole) are no reading too.
    g_raw_to_mm[raw] = mm >= 0.5 && mm < 65535.0 ? static_cast<std::uint16_t>(mm + 0.5) : kNoDepth;
  }
}

void depth_callback(freenect_device* device, void* depth, std::uint32_t /*timestamp*/) {
  auto* self = static_cast<FreenectCamera*>(freenect_get_user(device));
  self->on_depth(depth);
}

}  // namespace

FreenectCamera::~FreenectCamera() {
  close();
}

bool FreenectCamera::fail(const char* message) {
  std::snprintf(error_.data(), error_.size(), "%s", message);
  close();
  return false;
}

bool FreenectCamera::open(const FreenectOptions& options) {
  if (g_in_use.exchange(true)) {
    std::snprintf(error_.data(), error_.size(), "freenect: another FreenectCamera is open");
    return false;
  }
  opened_ = true;  // owns g_in_use from here; close() releases it
  options_ = options;
  if (running_fakenect()) {
    const char* path = std::getenv("FAKENECT_PATH");
    if (path == nullptr) return fail("fakenect: FAKENECT_PATH is not set");
    if (!validate_fakenect_recording(path, error_.data(), error_.size())) {
      close();
      return false;
    }
  }
  fill_raw_table();
  g_frames.reset();
  sequence_ = 0;
  device_lost_ = false;
  stop_ = false;
  if (freenect_init(&context_, nullptr) < 0) {
    context_ = nullptr;
    return fail("freenect: freenect_init failed");
  }
  freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
  if (freenect_num_devices(context_) <= options.device_index) {
    return fail("freenect: no Kinect at this index");
  }
  if (freenect_open_device(context_, &device_, options.device_index) < 0) {
    device_ = nullptr;
    return fail("freenect: cannot open the device");
  }
  freenect_set_user(device_, this);
  freenect_set_depth_callback(device_, depth_callback);
  if (freenect_set_depth_mode(device_, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM,
                                                                FREENECT_DEPTH_11BIT)) < 0 ||
      freenect_start_depth(device_) < 0) {
    return fail("freenect: cannot start the depth stream");
  }
  open_time_ = clock_.now();
  last_frame_time_ = open_time_;
  pump_thread_ = std::thread([this] { pump(); });
  error_[0] = '\0';
  return true;
}

void FreenectCamera::close() {
  stop_ = true;
  if (pump_thread_.joinable()) pump_thread_.join();
  if (device_ != nullptr) {
    freenect_stop_depth(device_);
    freenect_close_device(device_);
    device_ = nullptr;
  }
  if (context_ != nullptr) {
    freenect_shutdown(context_);
    context_ = nullptr;
  }
  if (opened_.exchange(false)) g_in_use = false;
  device_lost_ = true;  // a closed camera has no device
}

void FreenectCamera::pump() {
  while (!stop_.load(std::memory_order_relaxed)) {
    timeval timeout{0, kPumpTimeoutUs};
    const int result = freenect_process_events_timeout(context_, &timeout);
    if (result < 0 && result != kUsbInterrupted) {
      device_lost_ = true;
      return;
    }
  }
}

void FreenectCamera::on_depth(const void* raw) {
  DepthFrame& frame = g_frames.back();
  // fakenect hands over its file buffer just past the PGM header, which has an odd length: the
  // pixels are not 2-byte aligned, so each is copied out rather than loaded as a uint16_t.
  const auto* bytes = static_cast<const unsigned char*>(raw);
  for (int i = 0; i < kDepthPixels; ++i) {
    std::uint16_t value;
    std::memcpy(&value, bytes + 2 * static_cast<std::size_t>(i), sizeof value);
    frame.depth_mm[i] = g_raw_to_mm[value & 0x7ff];
  }
  frame.capture_time = clock_.now();
  frame.sequence = sequence_.load(std::memory_order_relaxed) + 1;
  g_frames.publish();
  last_frame_time_.store(frame.capture_time, std::memory_order_relaxed);
  sequence_.store(frame.sequence, std::memory_order_release);
}

CameraStatus FreenectCamera::status() const {
  if (!opened_ || device_lost_.load()) return CameraStatus::kNoDevice;
  const TimeNs silent = clock_.now() - last_frame_time_.load(std::memory_order_relaxed);
  return silent > options_.stall_timeout_ns ? CameraStatus::kStalled : CameraStatus::kStreaming;
}

const DepthFrame* FreenectCamera::latest() {
  if (!opened_) return nullptr;
  return g_frames.acquire();
}

}  // namespace aca::hal
