#pragma once
// Skeleton recordings loaded into the firmware's 15-joint measurement type, in the Kinect optical
// frame (x right, y down, z forward, metres; core/skeleton.hpp). Boot/tool code: it
// allocates. Each loader documents its joint and axis mapping in its header comment and in
// docs/tracking.md. Errors are one line, "FILE:LINE: message".
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/skeleton.hpp"

namespace aca::recordings {

struct SkeletonSequence {
  std::vector<SkeletonMeasurement> frames;  // time_ns from the frame numbers at frame_rate_hz
  double frame_rate_hz = 30.0;
};

struct LoadResult {
  SkeletonSequence sequence;
  std::string error;  // empty on success
};

// Documented limits (docs/tracking.md, "Recordings"): a frame number is a whole number within
// 1-kMaxSkeletonFrameNumber (a year at 30 Hz), every CAD-60 value within +-kMaxCad60Value mm,
// every UTKinect value within +-kMaxUtkinectValue m, a file of at most kMaxSkeletonFileBytes.
inline constexpr long kMaxSkeletonFrameNumber = 1'000'000'000;
inline constexpr double kMaxCad60Value = 1e5;
inline constexpr double kMaxUtkinectValue = 100.0;
inline constexpr std::size_t kMaxSkeletonFileBytes = 256u << 20;

// CAD-60 (Sung et al. 2011): NITE 15 joints in mm, OpenNI axes x right, y up, z forward.
LoadResult load_cad60(const std::string& path);
LoadResult parse_cad60(std::string_view text, const std::string& path);  // the fuzzers' entry
// UTKinect-Action3D (Xia et al. 2012): Kinect SDK 20 joints in m, SDK axes x to the sensor's
// left, y up, z forward; repeated frame numbers are dropped.
LoadResult load_utkinect(const std::string& path);
LoadResult parse_utkinect(std::string_view text, const std::string& path);

}  // namespace aca::recordings
