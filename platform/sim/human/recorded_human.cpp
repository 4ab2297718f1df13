#include "platform/sim/human/recorded_human.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "platform/recordings/bvh.hpp"
#include "platform/recordings/skeleton_sequence.hpp"

namespace aca::sim {
namespace {

constexpr double kAnkleHeightM = 0.07;
constexpr double kCmuMetresPerUnit = 0.0564;

using Frame = std::array<Eigen::Vector3d, kJointCount>;

// Kinect optical frame (x right, y down, z forward) -> floor frame (x forward, y left, z up).
Eigen::Vector3d optical_to_floor(const Eigen::Vector3d& p) {
  return {p.z(), -p.x(), -p.y()};
}

bool load_frames(const RecordedHumanSpec& spec, std::vector<Frame>& frames, double& period_s,
                 std::string& error) {
  if (spec.format == RecordingFormat::kBvh) {
    const recordings::BvhResult bvh = recordings::load_bvh(spec.file);
    if (!bvh.error.empty()) {
      error = bvh.error;
      return false;
    }
    period_s = bvh.motion.frame_time_s;
    // BVH axes: Y up; skip frame 0 (the CMU T-pose).
    for (std::size_t f = 1; f < bvh.motion.frames.size(); ++f) {
      Frame frame;
      for (int j = 0; j < kJointCount; ++j) {
        const Eigen::Vector3d& p = bvh.motion.frames[f][static_cast<std::size_t>(j)];
        frame[static_cast<std::size_t>(j)] =
            kCmuMetresPerUnit * Eigen::Vector3d(p.x(), -p.z(), p.y());
      }
      frames.push_back(frame);
    }
  } else {
    const recordings::LoadResult r = spec.format == RecordingFormat::kCad60
                                         ? recordings::load_cad60(spec.file)
                                         : recordings::load_utkinect(spec.file);
    if (!r.error.empty()) {
      error = r.error;
      return false;
    }
    period_s = 1.0 / r.sequence.frame_rate_hz;
    for (const SkeletonMeasurement& m : r.sequence.frames) {
      Frame frame;
      for (int j = 0; j < kJointCount; ++j) {
        frame[static_cast<std::size_t>(j)] =
            optical_to_floor(m.joint_kinect_m[static_cast<std::size_t>(j)]);
      }
      frames.push_back(frame);
    }
  }
  if (frames.size() < 2) {
    error = spec.file + ": the recording has fewer than 2 frames";
    return false;
  }
  return true;
}

}  // namespace

bool RecordedHuman::load(const RecordedHumanSpec& spec, std::string& error) {
  spec_ = spec;
  std::vector<Frame> frames;
  if (!load_frames(spec, frames, frame_period_s_, error)) return false;
  const Frame& first = frames.front();
  const Eigen::Vector3d hip = first[static_cast<std::size_t>(index(Joint::kHipCenter))];
  const double ankle = std::min(first[static_cast<std::size_t>(index(Joint::kRightFoot))].z(),
                                first[static_cast<std::size_t>(index(Joint::kLeftFoot))].z());
  const Eigen::Vector3d shift(-hip.x(), -hip.y(), kAnkleHeightM - ankle);
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(spec.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d place(spec.position_base_m.x(), spec.position_base_m.y(), 0.0);
  frames_base_m_.clear();
  for (const Frame& f : frames) {
    Frame placed;
    for (int j = 0; j < kJointCount; ++j) {
      placed[static_cast<std::size_t>(j)] = yaw * (f[static_cast<std::size_t>(j)] + shift) + place;
    }
    frames_base_m_.push_back(placed);
  }
  return true;
}

double RecordedHuman::duration_s() const {
  return static_cast<double>(frames_base_m_.size() - 1) * frame_period_s_ / spec_.time_scale;
}

void RecordedHuman::joints_at(double recording_t_s, Frame& out) const {
  const double span = static_cast<double>(frames_base_m_.size() - 1);
  double u = std::clamp(recording_t_s / frame_period_s_, 0.0, span);
  const auto k = static_cast<std::size_t>(std::min(std::floor(u), span - 1.0));
  const double w = u - static_cast<double>(k);
  for (int j = 0; j < kJointCount; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    out[jj] = (1.0 - w) * frames_base_m_[k][jj] + w * frames_base_m_[k + 1][jj];
  }
}

HumanTruth RecordedHuman::at(double t_s) const {
  HumanTruth truth;
  if (frames_base_m_.size() < 2 || t_s < spec_.start_s) return truth;
  const double recording_length = static_cast<double>(frames_base_m_.size() - 1) * frame_period_s_;
  double rt = (t_s - spec_.start_s) * spec_.time_scale;
  if (rt > recording_length) {
    if (!spec_.loop) return truth;  // the recording is over: the person has left
    rt = std::fmod(rt, recording_length);
  }
  truth.present = true;
  joints_at(rt, truth.joint_base_m);
  constexpr double kDt = 1e-3;
  Frame before, after;
  joints_at(rt - kDt * spec_.time_scale, before);
  joints_at(rt + kDt * spec_.time_scale, after);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    truth.velocity_base_mps[j] = (after[j] - before[j]) / (2.0 * kDt);
  }
  return truth;
}

}  // namespace aca::sim
