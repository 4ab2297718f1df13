#pragma once
// Depth-camera facade: the newest 640x480 depth frame (mm) and the stream's status. Backends own
// their frame buffers (statically allocated); the firmware gets a read-only view that stays
// valid until its next call to latest().
#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace aca::hal {

inline constexpr int kDepthWidth = 640;
inline constexpr int kDepthHeight = 480;
inline constexpr int kDepthPixels = kDepthWidth * kDepthHeight;
inline constexpr std::uint16_t kNoDepth = 0;  // depth_mm value of a pixel without a reading

struct DepthFrame {
  TimeNs capture_time = 0;
  std::uint32_t sequence = 0;  // increments by one per frame the camera produced
  // Pixels the backend could not fill (a short read): non-zero is a truncated frame, which
  // perception refuses (FrameVerdict::kTruncated). Zero by default, so frames can live in .bss.
  std::uint32_t missing_pixels = 0;
  std::array<std::uint16_t, kDepthPixels> depth_mm{};  // row-major, kNoDepth = no reading
};

enum class CameraStatus : std::uint8_t { kStreaming, kNoDevice, kStalled };

class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  virtual CameraStatus status() const = 0;
  // The newest frame, or nullptr when none has arrived yet. Compare sequence numbers to see
  // whether it is new.
  virtual const DepthFrame* latest() = 0;
};

}  // namespace aca::hal
