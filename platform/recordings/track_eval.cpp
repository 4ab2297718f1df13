#include "platform/recordings/track_eval.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "firmware/common/rt_state.hpp"
#include "firmware/tracking/human_tracker.hpp"

namespace aca::recordings {
namespace {

ACA_RT_STATE HumanTracker g_tracker;

struct Rms {
  double sum = 0;
  long n = 0;
  void add(double e2) {
    sum += e2;
    ++n;
  }
  double mm() const { return n > 0 ? 1e3 * std::sqrt(sum / n) : 0.0; }
};

double kinect_depth_sd(double z) {
  return 1.2e-3 + 1.9e-3 * (z - 0.4) * (z - 0.4);
}

// Mean over bones of the standard deviation of the bone's length.
struct BoneStats {
  std::array<double, kJointCount> sum{}, sum2{};
  std::array<long, kJointCount> n{};
  void add(const std::array<Eigen::Vector3d, kJointCount>& p,
           const std::array<bool, kJointCount>& ok) {
    for (std::size_t i = 1; i < kJointCount; ++i) {
      const std::size_t parent = static_cast<std::size_t>(kJointParent[i]);
      if (!ok[i] || !ok[parent]) continue;
      const double l = (p[i] - p[parent]).norm();
      sum[i] += l;
      sum2[i] += l * l;
      ++n[i];
    }
  }
  double mean_sd_mm() const {
    double total = 0;
    int bones = 0;
    for (std::size_t i = 1; i < kJointCount; ++i) {
      if (n[i] < 2) continue;
      const double mean = sum[i] / n[i];
      total += std::sqrt(std::max(0.0, sum2[i] / n[i] - mean * mean));
      ++bones;
    }
    return bones > 0 ? 1e3 * total / bones : 0.0;
  }
};

}  // namespace

MocapEval evaluate_mocap(const BvhMotion& motion, const TrackingConfig& config,
                         const MocapNoise& noise, double warmup_s) {
  MocapEval e;
  const auto truth = place_in_kinect_view(motion, noise.mid_depth_m);
  const int stride = std::max(1, static_cast<int>(std::lround((1.0 / 30.0) / motion.frame_time_s)));
  const int ahead = static_cast<int>(std::lround(0.1 / motion.frame_time_s));
  g_tracker.configure(config, Eigen::Isometry3d::Identity());
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> n01;
  Rms raw, filtered, predicted, hold;
  std::array<Rms, kJointCount> jraw, jfilt;
  for (std::size_t f = 1; f < truth.size(); f += static_cast<std::size_t>(stride)) {
    SkeletonMeasurement m;
    m.time_ns = from_seconds(static_cast<double>(f - 1) * motion.frame_time_s);
    m.person_detected = true;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const Eigen::Vector3d& p = truth[f][i];
      m.joint_kinect_m[i] =
          p + Eigen::Vector3d(noise.lateral_sd_m * n01(rng), noise.lateral_sd_m * n01(rng),
                              kinect_depth_sd(p.z()) * n01(rng));
      m.visible[i] = true;
      m.confidence[i] = 1.0f;
    }
    g_tracker.update(m);
    ++e.frames;
    if (to_seconds(m.time_ns) < warmup_s) continue;
    const HumanEstimate now = g_tracker.predict_to(m.time_ns);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const double r2 = (m.joint_kinect_m[i] - truth[f][i]).squaredNorm();
      const double f2 = (now.joint_base_m[i] - truth[f][i]).squaredNorm();
      raw.add(r2);
      filtered.add(f2);
      jraw[i].add(r2);
      jfilt[i].add(f2);
    }
    const std::size_t later = f + static_cast<std::size_t>(ahead);
    if (later >= truth.size()) continue;
    const HumanEstimate& pred = g_tracker.predict_to(m.time_ns + 100 * kNsPerMs);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      predicted.add((pred.joint_base_m[i] - truth[later][i]).squaredNorm());
      hold.add((m.joint_kinect_m[i] - truth[later][i]).squaredNorm());
    }
  }
  e.rmse_raw_mm = raw.mm();
  e.rmse_filtered_mm = filtered.mm();
  e.predict_100ms_mm = predicted.mm();
  e.hold_100ms_mm = hold.mm();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    e.joint_rmse_raw_mm[i] = jraw[i].mm();
    e.joint_rmse_filtered_mm[i] = jfilt[i].mm();
  }
  return e;
}

SkeletonEval evaluate_skeleton(const SkeletonSequence& seq, const TrackingConfig& config,
                               double warmup_s) {
  SkeletonEval e;
  g_tracker.configure(config, Eigen::Isometry3d::Identity());
  std::array<Rms, 3> hold, filt;
  BoneStats bones_raw, bones_filt;
  const auto& frames = seq.frames;
  std::array<bool, kJointCount> all{};
  all.fill(true);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const SkeletonMeasurement& m = frames[f];
    g_tracker.update(m);
    ++e.frames;
    if (to_seconds(m.time_ns - frames.front().time_ns) < warmup_s) continue;
    const HumanEstimate& now = g_tracker.predict_to(m.time_ns);
    if (!now.tracked) continue;
    bones_raw.add(m.joint_kinect_m, m.visible);
    bones_filt.add(now.joint_base_m, all);
    for (std::size_t h = 0; h < kHorizons.size(); ++h) {
      // The k-th next frame of the recording (UTKinect skips frames: its time stamp, not k/30 s,
      // is what the prediction is made for).
      const std::size_t g = f + static_cast<std::size_t>(kHorizons[h]);
      if (g >= frames.size()) continue;
      const HumanEstimate& pred = g_tracker.predict_to(frames[g].time_ns);
      for (std::size_t i = 0; i < kJointCount; ++i) {
        if (!m.visible[i] || !frames[g].visible[i]) continue;
        hold[h].add((m.joint_kinect_m[i] - frames[g].joint_kinect_m[i]).squaredNorm());
        filt[h].add((pred.joint_base_m[i] - frames[g].joint_kinect_m[i]).squaredNorm());
      }
    }
  }
  for (std::size_t h = 0; h < kHorizons.size(); ++h) {
    e.hold_err_mm[h] = hold[h].mm();
    e.filter_err_mm[h] = filt[h].mm();
  }
  e.bone_sd_raw_mm = bones_raw.mean_sd_mm();
  e.bone_sd_filtered_mm = bones_filt.mean_sd_mm();
  return e;
}

namespace {
std::string triple(const std::array<double, 3>& v) {
  std::ostringstream s;
  s << "{";
  for (std::size_t h = 0; h < kHorizons.size(); ++h)
    s << (h ? ", " : "") << "\"" << kHorizons[h] << "\": " << v[h];
  s << "}";
  return s.str();
}
}  // namespace

std::string to_json(const MocapEval& e) {
  std::ostringstream s;
  s << "{\"frames\": " << e.frames << ", \"rmse_raw_mm\": " << e.rmse_raw_mm
    << ", \"rmse_filtered_mm\": " << e.rmse_filtered_mm
    << ", \"predict_100ms_mm\": " << e.predict_100ms_mm
    << ", \"hold_100ms_mm\": " << e.hold_100ms_mm << "}";
  return s.str();
}

std::string to_json(const SkeletonEval& e) {
  std::ostringstream s;
  s << "{\"frames\": " << e.frames << ", \"hold_err_mm\": " << triple(e.hold_err_mm)
    << ", \"filter_err_mm\": " << triple(e.filter_err_mm)
    << ", \"bone_sd_raw_mm\": " << e.bone_sd_raw_mm
    << ", \"bone_sd_filtered_mm\": " << e.bone_sd_filtered_mm << "}";
  return s.str();
}

}  // namespace aca::recordings
