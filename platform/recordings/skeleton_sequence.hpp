#pragma once
// Skeleton recordings loaded into the firmware's 15-joint measurement type, in the Kinect optical
// frame (x right, y down, z forward, metres; core/skeleton.hpp). Boot/tool code: it
// allocates. Each loader documents its joint and axis mapping in its header comment and in
// docs/tracking.md. Errors are one line, "FILE:LINE: message".
#include <string>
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

// CAD-60 (Sung et al. 2011): NITE 15 joints in mm, OpenNI axes x right, y up, z forward.
LoadResult load_cad60(const std::string& path);
// UTKinect-Action3D (Xia et al. 2012): Kinect SDK 20 joints in m, SDK axes x to the sensor's
// left, y up, z forward; repeated frame numbers are dropped.
LoadResult load_utkinect(const std::string& path);

}  // namespace aca::recordings
