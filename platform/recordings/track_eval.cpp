#include "platform/recordings/track_eval.hpp"

#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <vector>

#include "core/rt_state.hpp"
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

namespace {

// Lateral (x, y) noise: lateral_px pixels of the 320x240 map the skeleton is inferred on
// (57 deg horizontal field of view), so it grows linearly with depth.
double kinect_lateral_sd(double z, double px) {
  return px * z * 2.0 * std::tan(28.5 * M_PI / 180.0) / 320.0;
}

}  // namespace

void for_each_mocap_pass(const BvhMotion& motion, const MocapNoise& noise, unsigned first_seed,
                         int draws, const std::function<void(const MocapPass&)>& visit) {
  const MocapTruth truth = place_in_kinect_view(motion, noise.mid_depth_m);
  const auto stride =
      static_cast<std::size_t>(std::max(1L, std::lround((1.0 / 30.0) / motion.frame_time_s)));
  MocapPass pass;
  for (std::size_t phase = 0; phase < stride; ++phase) {
    for (int s = 0; s < draws; ++s) {
      std::mt19937 rng(first_seed +
                       static_cast<unsigned>(static_cast<std::size_t>(s) * stride + phase));
      std::normal_distribution<double> n01;
      pass.measured.clear();
      pass.truth_frame.clear();
      pass.truth = &truth;
      for (std::size_t f = 1 + phase; f < truth.size(); f += stride) {
        SkeletonMeasurement m;
        m.time_ns = from_seconds(static_cast<double>(f - 1 - phase) * motion.frame_time_s);
        m.person_detected = true;
        for (std::size_t i = 0; i < kJointCount; ++i) {
          const Eigen::Vector3d& p = truth[f][i];
          const double lat = noise.scale * kinect_lateral_sd(p.z(), noise.lateral_px);
          const double depth = noise.scale * kinect_depth_sd(p.z());
          m.joint_kinect_m[i] =
              p + Eigen::Vector3d(lat * n01(rng), lat * n01(rng), depth * n01(rng));
          m.visible[i] = true;
          m.confidence[i] = 1.0f;
        }
        pass.measured.push_back(m);
        pass.truth_frame.push_back(f);
      }
      visit(pass);
    }
  }
}

namespace {

// Estimated against true velocities: error power and the projection on the truth.
struct VelocityStats {
  Rms error;
  double dot = 0, truth2 = 0;
  void add(const Eigen::Vector3d& v_est, const Eigen::Vector3d& v_true) {
    error.add((v_est - v_true).squaredNorm());
    dot += v_est.dot(v_true);
    truth2 += v_true.squaredNorm();
  }
  double rmse_mps() const { return 1e-3 * error.mm(); }
  double bias_ratio() const { return truth2 > 0 ? dot / truth2 : 0.0; }
};

// Errors within 1, 2, 3 reported sigma, coordinate by coordinate.
struct Coverage {
  std::array<long, 3> within{};
  long n = 0;
  void add(const Eigen::Vector3d& error, const Eigen::Matrix3d& cov) {
    for (int c = 0; c < 3; ++c) {
      const double sd = std::sqrt(std::max(cov(c, c), 0.0));
      for (std::size_t k = 0; k < within.size(); ++k) {
        if (std::abs(error(c)) <= static_cast<double>(k + 1) * sd) ++within[k];
      }
      ++n;
    }
  }
  std::array<double, 3> shares() const {
    std::array<double, 3> out{};
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = n > 0 ? static_cast<double>(within[k]) / static_cast<double>(n) : 0.0;
    return out;
  }
};

struct MocapAccum {
  Rms raw, filtered, predicted, hold;
  std::array<Rms, kJointCount> jraw, jfilt;
  VelocityStats vel, vel_100ms;
  Coverage coverage, vel_coverage, coverage_100ms, vel_coverage_100ms;
  int frames = 0;
};

// The clip's joint velocity at frame f (central difference, one-sided at the ends).
Eigen::Vector3d true_velocity(const MocapTruth& truth, std::size_t f, std::size_t joint,
                              double frame_time_s) {
  const std::size_t lo = f > 0 ? f - 1 : f;
  const std::size_t hi = f + 1 < truth.size() ? f + 1 : f;
  return (truth[hi][joint] - truth[lo][joint]) / (static_cast<double>(hi - lo) * frame_time_s);
}

// The tracker over one 30 Hz pass with its noise draw.
void track_pass(const MocapPass& pass, double frame_time_s, const TrackingConfig& config,
                double warmup_s, MocapAccum& a) {
  const MocapTruth& truth = *pass.truth;
  const auto ahead = static_cast<std::size_t>(std::lround(0.1 / frame_time_s));
  g_tracker.configure(config, Eigen::Isometry3d::Identity());
  for (std::size_t k = 0; k < pass.measured.size(); ++k) {
    const SkeletonMeasurement& m = pass.measured[k];
    const std::size_t f = pass.truth_frame[k];
    g_tracker.update(m);
    if (to_seconds(m.time_ns) < warmup_s) continue;
    ++a.frames;
    const HumanEstimate now = g_tracker.predict_to(m.time_ns);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const double r2 = (m.joint_kinect_m[i] - truth[f][i]).squaredNorm();
      const double f2 = (now.joint_base_m[i] - truth[f][i]).squaredNorm();
      a.raw.add(r2);
      a.filtered.add(f2);
      a.jraw[i].add(r2);
      a.jfilt[i].add(f2);
    }
    // Between this measurement and the next: every 120 Hz instant the loop could ask for.
    const std::size_t next = k + 1 < pass.truth_frame.size() ? pass.truth_frame[k + 1] : f + 1;
    for (std::size_t g = f; g < next && g < truth.size(); ++g) {
      const HumanEstimate& e =
          g_tracker.predict_to(m.time_ns + from_seconds(static_cast<double>(g - f) * frame_time_s));
      for (std::size_t i = 0; i < kJointCount; ++i) {
        const Eigen::Vector3d v_true = true_velocity(truth, g, i, frame_time_s);
        a.vel.add(e.velocity_base_mps[i], v_true);
        a.coverage.add(e.joint_base_m[i] - truth[g][i], e.joint_cov_base_m2[i]);
        a.vel_coverage.add(e.velocity_base_mps[i] - v_true, e.velocity_cov_base_m2ps2[i]);
      }
    }
    const std::size_t later = f + ahead;
    if (later >= truth.size()) continue;
    const HumanEstimate& pred = g_tracker.predict_to(m.time_ns + 100 * kNsPerMs);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      a.predicted.add((pred.joint_base_m[i] - truth[later][i]).squaredNorm());
      a.hold.add((m.joint_kinect_m[i] - truth[later][i]).squaredNorm());
      const Eigen::Vector3d v_true = true_velocity(truth, later, i, frame_time_s);
      a.vel_100ms.add(pred.velocity_base_mps[i], v_true);
      a.coverage_100ms.add(pred.joint_base_m[i] - truth[later][i], pred.joint_cov_base_m2[i]);
      a.vel_coverage_100ms.add(pred.velocity_base_mps[i] - v_true, pred.velocity_cov_base_m2ps2[i]);
    }
  }
}

}  // namespace

MocapEval evaluate_mocap(const BvhMotion& motion, const TrackingConfig& config,
                         const MocapNoise& noise, double warmup_s) {
  MocapAccum a;
  // Every 30 Hz phase of the 120 Hz clip, each with `seeds` noise draws: a 3 s clip gives
  // 4 x 90 frames per seed instead of 90.
  for_each_mocap_pass(motion, noise, noise.seed, noise.seeds, [&](const MocapPass& pass) {
    track_pass(pass, motion.frame_time_s, config, warmup_s, a);
  });
  MocapEval e;
  e.frames = a.frames;
  e.rmse_raw_mm = a.raw.mm();
  e.rmse_filtered_mm = a.filtered.mm();
  e.predict_100ms_mm = a.predicted.mm();
  e.hold_100ms_mm = a.hold.mm();
  e.vel_rmse_mps = a.vel.rmse_mps();
  e.vel_bias_ratio = a.vel.bias_ratio();
  e.vel_rmse_100ms_mps = a.vel_100ms.rmse_mps();
  e.vel_bias_ratio_100ms = a.vel_100ms.bias_ratio();
  e.sigma_coverage = a.coverage.shares();
  e.vel_sigma_coverage = a.vel_coverage.shares();
  e.sigma_coverage_100ms = a.coverage_100ms.shares();
  e.vel_sigma_coverage_100ms = a.vel_coverage_100ms.shares();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    e.joint_rmse_raw_mm[i] = a.jraw[i].mm();
    e.joint_rmse_filtered_mm[i] = a.jfilt[i].mm();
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
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const SkeletonMeasurement& m = frames[f];
    g_tracker.update(m);
    ++e.frames;
    if (to_seconds(m.time_ns - frames.front().time_ns) < warmup_s) continue;
    const HumanEstimate& now = g_tracker.predict_to(m.time_ns);
    if (!now.tracked) continue;
    // Like with like: the same bones of the same frames, those whose two ends the filter used.
    const auto used = HumanTracker::observation(m, config.min_confidence).usable;
    bones_raw.add(m.joint_kinect_m, used);
    bones_filt.add(now.joint_base_m, used);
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
std::string list(const std::array<double, 3>& v) {
  std::ostringstream s;
  s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return s.str();
}

}  // namespace

std::string to_json(const MocapEval& e) {
  std::ostringstream s;
  s << "{\"frames\": " << e.frames << ", \"rmse_raw_mm\": " << e.rmse_raw_mm
    << ", \"rmse_filtered_mm\": " << e.rmse_filtered_mm
    << ", \"predict_100ms_mm\": " << e.predict_100ms_mm
    << ", \"hold_100ms_mm\": " << e.hold_100ms_mm << ", \"vel_rmse_mps\": " << e.vel_rmse_mps
    << ", \"vel_bias_ratio\": " << e.vel_bias_ratio
    << ", \"vel_rmse_100ms_mps\": " << e.vel_rmse_100ms_mps
    << ", \"vel_bias_ratio_100ms\": " << e.vel_bias_ratio_100ms
    << ", \"sigma_coverage\": " << list(e.sigma_coverage)
    << ", \"vel_sigma_coverage\": " << list(e.vel_sigma_coverage)
    << ", \"sigma_coverage_100ms\": " << list(e.sigma_coverage_100ms)
    << ", \"vel_sigma_coverage_100ms\": " << list(e.vel_sigma_coverage_100ms) << "}";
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
