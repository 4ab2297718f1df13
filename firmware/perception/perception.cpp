#include "firmware/perception/perception.hpp"

#include <algorithm>
#include <numeric>

namespace aca::perception {

void Perception::configure(const PerceptionConfig& config) {
  config_ = config;
  intrinsics_ = kinect_depth_intrinsics();
  rays_.init(intrinsics_);
  body_.up = config.up_kinect.normalized();
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX();
  body_.lateral = (x - x.dot(body_.up) * body_.up).normalized();
  body_.forward = body_.up.cross(body_.lateral);
  if (body_.forward.z() < 0.0f) body_.forward = -body_.forward;
  reset();
}

void Perception::reset() {
  background_.reset();
  has_track_ = false;
  sequence_ = 0;
  last_digest_ = 0;
  result_ = PerceptionResult{};
}

int Perception::subsample(const hal::DepthFrame& frame) {
  int valid = 0;
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t z = frame.depth_mm[pixel_of_cell(cell)];
    depth_mm_[cell] = z;
    valid += z != hal::kNoDepth ? 1 : 0;
  }
  return valid;
}

bool Perception::repeats_last_frame() {
  const std::uint64_t digest =
      std::accumulate(depth_mm_.begin(), depth_mm_.end(), std::uint64_t{0xcbf29ce484222325ull},
                      [](std::uint64_t h, std::uint16_t z) { return (h ^ z) * 0x100000001b3ull; });
  const bool repeated = digest == last_digest_;
  last_digest_ = digest;
  return repeated;
}

void Perception::classify_cells() {
  const bool arm_present = arm_.count() > 0;
  int foreground = 0, robot = 0;
  for (int cell = 0; cell < kGridCells; ++cell) {
    mask_[cell] = kCellBackground;
    if (!background_.is_foreground(cell, depth_mm_[cell], config_)) continue;
    float d = 1e9f;
    if (arm_present) d = arm_.distance(rays_.point(cell, depth_mm_[cell] * 1e-3f));
    arm_distance_m_[cell] = d;
    if (d < config_.self_filter_margin_m) {
      mask_[cell] = kCellRobot;
      ++robot;
    } else {
      mask_[cell] = kCellForeground;
      ++foreground;
    }
  }
  result_.foreground_cells = foreground;
  result_.robot_cells = robot;
}

// The tracked person: the candidate nearest the last tracked centroid within the gate; else
// (first detection, or the track jumped) the largest candidate by visible area.
int Perception::choose_tracked() const {
  const int n = segmentation_.candidates();
  if (n == 0) return -1;
  int best = -1;
  if (has_track_) {
    float best_d = config_.track_gate_m;
    for (int i = 0; i < n; ++i) {
      const float d =
          (segmentation_.candidate(i).centroid_kinect_m - track_centroid_kinect_m_).norm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
  }
  if (best >= 0) return best;
  best = 0;
  for (int i = 1; i < n; ++i) {
    if (segmentation_.candidate(i).area_m2 > segmentation_.candidate(best).area_m2) best = i;
  }
  return best;
}

// Background cells follow the scene at background_alpha; foreground that is no person (and not
// the robot) fades in at absorb_alpha; person candidates never change the background.
void Perception::update_background() {
  const auto& labels = segmentation_.labels();
  for (int cell = 0; cell < kGridCells; ++cell) {
    if (mask_[cell] == kCellBackground) {
      background_.update(cell, depth_mm_[cell], config_.background_alpha);
    } else if (mask_[cell] == kCellForeground && labels[cell] == Segmentation::kNoise) {
      background_.absorb(cell, depth_mm_[cell], config_.absorb_alpha);
    }
  }
}

namespace {

void keep_nearer(const Component& c, NearestPoint& p) {
  if (p.valid && c.nearest_m >= p.distance_m) return;
  p.valid = true;
  p.distance_m = c.nearest_m;
  p.p_kinect_m = c.nearest_kinect_m.cast<double>();
}

}  // namespace

// Every candidate counts for the nearest point (r.nearest_*: a person's). For safety it is split
// by whom it belongs to, because the tracked person's grows at the tracked speed and everything
// else at the worst case; the nearest piece that may be part of a person joins the untracked.
void Perception::find_nearest_points(PerceptionResult& r) const {
  r.tracked_nearest = r.untracked_nearest = NearestPoint{};
  if (arm_.count() == 0) return;
  NearestPoint all;
  for (int i = 0; i < r.candidates; ++i) {
    const Component& c = segmentation_.candidate(i);
    keep_nearer(c, all);
    keep_nearer(c, i == r.tracked ? r.tracked_nearest : r.untracked_nearest);
  }
  if (segmentation_.has_obstacle())
    keep_nearer(segmentation_.nearest_obstacle(), r.untracked_nearest);
  r.has_nearest = all.valid;
  r.nearest_m = all.distance_m;
  r.nearest_kinect_m = all.p_kinect_m;
}

// The first-detection initialisation, replaced by the body model's fit when the tracker's
// prediction is for this person (its joints' mean within the track gate of the candidate's
// centroid) and the fit (from the prediction or from the initialisation) converges.
void Perception::fit_skeleton(const Component& person, const SkeletonPrior* prior) {
  SkeletonMeasurement& out = result_.skeleton;
  skeleton_fit_.fit(depth_mm_, segmentation_.labels(), person, rays_, body_, config_, out);
  result_.skeleton_source = SkeletonSource::kInitialisation;
  if (config_.model_fit && prior != nullptr && prior->valid) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& j : prior->joint_kinect_m) mean += j / kJointCount;
    const bool matches =
        (mean.cast<float>() - person.centroid_kinect_m).norm() < config_.track_gate_m;
    if (matches && model_fit_.fit(depth_mm_, segmentation_.labels(), person, rays_, *prior, out)) {
      result_.skeleton_source = SkeletonSource::kModelFit;
    }
  }
}

const PerceptionResult& Perception::process(const hal::DepthFrame& frame,
                                            std::span<const Capsule> capsules_base,
                                            const Eigen::Isometry3d& base_from_kinect,
                                            const SkeletonPrior* prior) {
  PerceptionResult& r = result_;
  r.skeleton.time_ns = frame.capture_time;
  r.skeleton.sequence = ++sequence_;
  r.skeleton.person_detected = false;
  r.skeleton.visible.fill(false);
  r.skeleton.confidence.fill(0.0f);
  r.candidates = 0;
  r.tracked = -1;
  r.skeleton_source = SkeletonSource::kNone;
  r.has_nearest = false;
  r.tracked_nearest = r.untracked_nearest = NearestPoint{};
  r.foreground_cells = r.robot_cells = 0;
  r.valid_cells = subsample(frame);
  const bool repeated = repeats_last_frame();
  if (background_.frames_learned() < config_.learn_frames) {
    background_.learn(depth_mm_);
    if (background_.frames_learned() == config_.learn_frames) background_.finish_learning();
    r.verdict = FrameVerdict::kLearning;
    return r;
  }
  if (r.valid_cells == 0) {
    r.verdict = FrameVerdict::kNoReadings;
    return r;
  }
  if (repeated) {
    r.verdict = FrameVerdict::kRepeated;
    return r;
  }
  r.verdict = FrameVerdict::kProcessed;
  arm_.set(capsules_base, base_from_kinect);
  classify_cells();
  r.candidates =
      segmentation_.run(depth_mm_, mask_, arm_distance_m_, rays_, intrinsics_, body_, config_);
  r.tracked = choose_tracked();
  find_nearest_points(r);
  has_track_ = r.tracked >= 0;
  if (has_track_) {
    const Component& person = segmentation_.candidate(r.tracked);
    track_centroid_kinect_m_ = person.centroid_kinect_m;
    fit_skeleton(person, prior);
    r.skeleton.person_detected = true;
  }
  update_background();
  return r;
}

}  // namespace aca::perception
