#pragma once
// BVH motion capture (CMU database, Hahne's BVH conversion) -> true 15-joint trajectories.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/skeleton.hpp"

namespace aca::recordings {

struct BvhMotion {
  double frame_time_s = 0.0;
  // Joint positions per frame, in the file's own axes (Y up) and units.
  std::vector<std::array<Eigen::Vector3d, kJointCount>> frames;
};

struct BvhResult {
  BvhMotion motion;
  std::string error;
};

// Parses the file and maps CMU joints to the paper's 15: head = Head, shoulder centre = Neck,
// shoulders = {Right,Left}Arm, elbows = {Right,Left}ForeArm, wrists = {Right,Left}Hand, hip centre
// = Hips, hips = {Right,Left}UpLeg, knees = {Right,Left}Leg, feet = {Right,Left}Foot (the ankle,
// as the Kinect's foot joint). Frame 0 (the CMU T-pose) is kept; callers skip it.
// Errors are one line, "FILE:LINE: message". Documented limits (docs/tracking.md, "Recordings"):
// at most kMaxBvhJoints joints, 0-6 CHANNELS each ([XYZ]position, [XYZ]rotation), 1 to
// kMaxBvhFrames frames, a frame time within [kMinBvhFrameTimeS, kMaxBvhFrameTimeS], every value
// finite and within +-kMaxBvhValue (file units or degrees), a file of at most kMaxBvhBytes.
inline constexpr std::size_t kMaxBvhJoints = 256;
inline constexpr long kMaxBvhFrames = 200000;  // 27 min at CMU's 120 Hz
inline constexpr double kMinBvhFrameTimeS = 1e-4;
inline constexpr double kMaxBvhFrameTimeS = 1.0;
inline constexpr double kMaxBvhValue = 1e5;
inline constexpr std::size_t kMaxBvhBytes = 256u << 20;
BvhResult load_bvh(const std::string& path);
// The same from text in memory (path names it in messages): the fuzzers' entry.
BvhResult parse_bvh(std::string_view text, const std::string& path);

// Places the motion in the Kinect optical frame: scaled to metres (CMU: 0.0564 m per unit), Y up
// -> y down (a rotation of pi about x: x_k = X, y_k = -Y, z_k = -Z), then turned about the
// vertical so that the walk goes across the view (+x) and shifted so that the hip path's middle is
// at depth mid_depth_m, centred in x, with the feet near y_floor_m.
std::vector<std::array<Eigen::Vector3d, kJointCount>> place_in_kinect_view(
    const BvhMotion& motion, double mid_depth_m = 2.0, double y_floor_m = 1.0,
    double metres_per_unit = 0.0564);

}  // namespace aca::recordings
