#include "firmware/perception/hidden_people.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "firmware/perception/segmentation.hpp"

namespace aca::perception {

namespace {

// How far a person can have gone from a point in elapsed_s: his body's extent (the nearest
// point of a body moves over its surface between frames) plus walking at the worst-case speed.
float reach_m(TimeNs elapsed_ns, const HiddenPeopleConfig& config) {
  return config.body_radius_m + config.speed_mps * static_cast<float>(to_seconds(elapsed_ns));
}

bool any_within(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& p, float radius_m) {
  return std::any_of(points.begin(), points.end(),
                     [&](const Eigen::Vector3f& q) { return (q - p).norm() <= radius_m; });
}

}  // namespace

void HiddenPeople::reset() {
  held_.clear();
  previous_count_ = 0;
  previous_ns_ = 0;
}

namespace {

// The cells around a held person's pixel that are looked at: depth edges and the projector's
// shadow leave cells without a reading right beside a silhouette, so one pixel says too little.
constexpr int kWindowCells = 3;  // +-3 cells: +-6 px, 2-4 cm at 2-3 m

enum class CellSays : std::uint8_t { kNothing, kPast, kExplained, kMayHide };

// What one cell says of a person who was at depth z_m: a reading beyond him (he is not on this
// ray), a person candidate's surface or the background at his depth (what is there is known),
// or anything that may be him or hide him (a nearer surface, the self-filter's cells or a
// rejected piece at his depth).
CellSays cell_says(std::size_t cell, float z_m, const GridView& view, float margin_m) {
  const std::uint16_t z_mm = view.depth_mm[cell];
  if (z_mm == hal::kNoDepth) return CellSays::kNothing;
  const float reading_m = z_mm * 1e-3f;
  if (reading_m > z_m + margin_m) return CellSays::kPast;
  if (reading_m < z_m - margin_m) return CellSays::kMayHide;
  const std::uint16_t label = view.labels[cell];
  const bool candidate =
      view.mask[cell] == kCellForeground && label != 0 && label <= kMaxCandidates;
  return candidate || view.mask[cell] == kCellBackground ? CellSays::kExplained
                                                         : CellSays::kMayHide;
}

}  // namespace

bool sees_past(const Eigen::Vector3f& p_kinect_m, const GridView& view, float margin_m) {
  if (!(p_kinect_m.z() > 0.0f)) return false;
  const KinectIntrinsics& k = view.intrinsics;
  const long col = std::lround((k.fx * p_kinect_m.x() / p_kinect_m.z() + k.cx) / kGridStep);
  const long row = std::lround((k.fy * p_kinect_m.y() / p_kinect_m.z() + k.cy) / kGridStep);
  if (col < 0 || col >= kGridWidth || row < 0 || row >= kGridHeight) return false;
  bool any = false;
  for (long r = std::max(0L, row - kWindowCells);
       r <= std::min<long>(kGridHeight - 1, row + kWindowCells); ++r) {
    for (long c = std::max(0L, col - kWindowCells);
         c <= std::min<long>(kGridWidth - 1, col + kWindowCells); ++c) {
      const CellSays says =
          cell_says(static_cast<std::size_t>(r * kGridWidth + c), p_kinect_m.z(), view, margin_m);
      if (says == CellSays::kMayHide) return false;
      any = any || says != CellSays::kNothing;
    }
  }
  return any;
}

// A new reading is one person coming back into view: the nearest held person who can have got
// there is him (one each: two hidden people need two readings to be released).
void HiddenPeople::release_reappeared(const Eigen::Vector3f& p_kinect_m, TimeNs now_ns,
                                      const HiddenPeopleConfig& config) {
  int best = -1;
  float best_d = 0.0f;
  for (int i = 0; i < count(); ++i) {
    const float d = (held(i).p_kinect_m - p_kinect_m).norm();
    if (d <= reach_m(now_ns - held(i).last_seen_ns, config) && (best < 0 || d < best_d)) {
      best = i;
      best_d = d;
    }
  }
  if (best >= 0) held_.erase(best);
}

void HiddenPeople::update(std::span<const Eigen::Vector3f> seen_kinect_m, TimeNs now_ns,
                          const ArmDistance& arm, const GridView& view,
                          const HiddenPeopleConfig& config) {
  const std::span<const Eigen::Vector3f> previous(previous_.data(),
                                                  static_cast<std::size_t>(previous_count_));
  const float frame_reach_m = reach_m(now_ns - previous_ns_, config);
  for (const Eigen::Vector3f& p : previous) {
    const float d_m = arm.distance(p);
    if (d_m < config.hold_within_m && !any_within(seen_kinect_m, p, frame_reach_m)) {
      held_.add(HeldPerson{p, previous_ns_}, d_m);
    }
  }
  for (const Eigen::Vector3f& s : seen_kinect_m) {
    if (!any_within(previous, s, frame_reach_m)) release_reappeared(s, now_ns, config);
  }
  for (int i = count() - 1; i >= 0; --i) {
    if (sees_past(held(i).p_kinect_m, view, config.see_past_margin_m)) held_.erase(i);
  }
  previous_count_ = 0;
  for (const Eigen::Vector3f& s : seen_kinect_m) {
    if (previous_count_ == kMaxReadings) break;
    previous_[static_cast<std::size_t>(previous_count_++)] = s;
  }
  previous_ns_ = now_ns;
}

}  // namespace aca::perception
