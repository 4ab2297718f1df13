#pragma once
// Accuracy of the skeleton tracker on recordings (aca track-eval and its test).
//
// Mocap (BVH): the truth is known. Sampled at 30 Hz, Kinect depth noise added (design brief
// section 8: sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2 / m^2 along the optical axis, plus
// lateral_px pixels in x and y), every 30 Hz phase of the 120 Hz clip, several noise draws, then:
// RMSE of raw and filtered joints against the truth, and of the 100 ms-ahead prediction (and of
// holding the last measurement, for scale). Real skeletons (CAD-60, UTKinect): no truth. Prediction
// k = 1, 3, 10 frames ahead against the measurement that arrives then, versus holding the last
// measurement; bone-length standard deviation of raw and filtered skeletons (a rigid body has
// constant bones). The first warmup_s of every run is left out of the statistics (0.3 s for mocap:
// 35_23 lasts only 1.36 s; the filter has converged after ~5 frames).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "firmware/tracking/tracking_config.hpp"
#include "platform/recordings/bvh.hpp"
#include "platform/recordings/skeleton_sequence.hpp"

namespace aca::recordings {

struct MocapEval {
  int frames = 0;
  double rmse_raw_mm = 0, rmse_filtered_mm = 0, predict_100ms_mm = 0, hold_100ms_mm = 0;
  std::array<double, kJointCount> joint_rmse_raw_mm{}, joint_rmse_filtered_mm{};
  // Velocities handed out by predict_to against the clip's (central difference of the 120 Hz
  // truth), at every 120 Hz instant from a measurement to the next (what the loop sees between
  // frames) and 100 ms after the measurement (the sensing latency). Bias ratio = sum(v_est .
  // v_true) / sum(|v_true|^2): 1 = unbiased, below 1 = too slow.
  double vel_rmse_mps = 0, vel_bias_ratio = 0;
  double vel_rmse_100ms_mps = 0, vel_bias_ratio_100ms = 0;
  // Share of the joint position errors (each coordinate against its own reported sd, at the same
  // instants as the velocities) within 1, 2, 3 sigma; a consistent Gaussian gives 68.3 / 95.4 /
  // 99.7 %. The same for the velocities.
  std::array<double, 3> sigma_coverage{}, vel_sigma_coverage{};
  // The same 100 ms after the measurement (the horizon the control loop predicts over).
  std::array<double, 3> sigma_coverage_100ms{}, vel_sigma_coverage_100ms{};
};

struct MocapNoise {
  // Lateral sd in pixels of the 320x240 map the skeleton is inferred on (57 deg): 1 px is
  // 6.8 mm at 2 m, the body-part classifier's resolution.
  double lateral_px = 1.0;
  unsigned seed = 1;
  int seeds = 4;  // noise draws per 30 Hz phase of the clip
  double mid_depth_m = 2.0;
  // Multiplies both sds (lateral and depth). 0 measures the filter's lag alone (noise-free input):
  // the filtered error then splits into lag and passed noise (docs/tracking.md, "Why 60 %").
  double scale = 1.0;
};

using MocapTruth = std::vector<std::array<Eigen::Vector3d, kJointCount>>;

// One 30 Hz pass over a clip placed in the Kinect's view, with its own noise draw.
struct MocapPass {
  const MocapTruth* truth = nullptr;          // every frame of the clip
  std::vector<SkeletonMeasurement> measured;  // 30 Hz, noisy; time 0 at the pass's first frame
  std::vector<std::size_t> truth_frame;       // the clip frame of each measurement
};

// Every 30 Hz phase of the clip, `draws` noise draws each (seeds first_seed + draw * phases +
// phase): the passes evaluate_mocap runs (first_seed = noise.seed, draws = noise.seeds).
void for_each_mocap_pass(const BvhMotion& motion, const MocapNoise& noise, unsigned first_seed,
                         int draws, const std::function<void(const MocapPass&)>& visit);

MocapEval evaluate_mocap(const BvhMotion& motion, const TrackingConfig& config,
                         const MocapNoise& noise = {}, double warmup_s = 0.3);

inline constexpr std::array<int, 3> kHorizons = {1, 3, 10};

struct SkeletonEval {
  int frames = 0;
  std::array<double, 3> hold_err_mm{}, filter_err_mm{};
  double bone_sd_raw_mm = 0, bone_sd_filtered_mm = 0;
};

SkeletonEval evaluate_skeleton(const SkeletonSequence& seq, const TrackingConfig& config,
                               double warmup_s = 1.0);

std::string to_json(const MocapEval& e);
std::string to_json(const SkeletonEval& e);

}  // namespace aca::recordings
