#include "firmware/perception/segmentation.hpp"

#include <algorithm>
#include <cstdlib>

namespace aca::perception {
namespace {

constexpr std::uint16_t kInProgress = 0xfffe;  // label of the component being flooded

bool continuous(std::uint16_t a_mm, std::uint16_t b_mm, const PerceptionConfig& config) {
  const float tolerance = config.continuity_mm + config.continuity_steps * disparity_step_mm(a_mm);
  return std::abs(static_cast<int>(a_mm) - static_cast<int>(b_mm)) < tolerance;
}

}  // namespace

int Segmentation::run(const std::array<std::uint16_t, kGridCells>& depth_mm,
                      const std::array<std::uint8_t, kGridCells>& mask,
                      const std::array<float, kGridCells>& arm_distance_m, const GridRays& rays,
                      const KinectIntrinsics& intrinsics, const BodyFrame& body,
                      const PerceptionConfig& config) {
  labels_.fill(0);
  candidates_ = 0;
  has_obstacle_ = false;
  for (int cell = 0; cell < kGridCells; ++cell) {
    if (mask[cell] != kCellForeground || labels_[cell] != 0) continue;
    const Component c =
        flood(cell, kInProgress, depth_mm, mask, arm_distance_m, rays, intrinsics, body, config);
    // flood() left the component's cells in queue_[0 .. c.cells).
    if (is_person(c, config) && candidates_ < kMaxCandidates) {
      components_[candidates_] = c;
      components_[candidates_].label = static_cast<std::uint16_t>(candidates_ + 1);
      relabel(c.cells, components_[candidates_].label);
      ++candidates_;
    } else {
      relabel(c.cells, kNoise);
      keep_if_nearest_obstacle(c, config);
    }
  }
  return candidates_;
}

Component Segmentation::flood(int seed, std::uint16_t label,
                              const std::array<std::uint16_t, kGridCells>& depth,
                              const std::array<std::uint8_t, kGridCells>& mask,
                              const std::array<float, kGridCells>& arm_distance_m,
                              const GridRays& rays, const KinectIntrinsics& intrinsics,
                              const BodyFrame& body, const PerceptionConfig& config) {
  Component c;
  c.up_min_m = c.lateral_min_m = 1e9f;
  c.up_max_m = c.lateral_max_m = -1e9f;
  c.row_min = kGridHeight;
  c.row_max = -1;
  c.nearest_m = 1e9f;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int head = 0, tail = 0;
  queue_[tail++] = seed;
  labels_[seed] = label;
  while (head < tail) {
    const int cell = queue_[head++];
    const std::uint16_t z_mm = depth[cell];
    const float z_m = z_mm * 1e-3f;
    const Eigen::Vector3f p = rays.point(cell, z_m);
    sum += p;
    c.area_m2 += GridRays::cell_area(intrinsics, z_m);
    const float up = p.dot(body.up), lateral = p.dot(body.lateral);
    c.up_min_m = std::min(c.up_min_m, up);
    c.up_max_m = std::max(c.up_max_m, up);
    c.lateral_min_m = std::min(c.lateral_min_m, lateral);
    c.lateral_max_m = std::max(c.lateral_max_m, lateral);
    const int row = cell / kGridWidth, col = cell % kGridWidth;
    c.row_min = std::min(c.row_min, row);
    c.row_max = std::max(c.row_max, row);
    if (arm_distance_m[cell] < c.nearest_m) {
      c.nearest_m = arm_distance_m[cell];
      c.nearest_kinect_m = p;
    }
    const int neighbours[4] = {col > 0 ? cell - 1 : -1, col < kGridWidth - 1 ? cell + 1 : -1,
                               row > 0 ? cell - kGridWidth : -1,
                               row < kGridHeight - 1 ? cell + kGridWidth : -1};
    for (int n : neighbours) {
      if (n < 0 || mask[n] != kCellForeground || labels_[n] != 0) continue;
      if (!continuous(z_mm, depth[n], config)) continue;
      labels_[n] = label;
      queue_[tail++] = n;
    }
  }
  c.cells = tail;
  c.centroid_kinect_m = sum / static_cast<float>(tail);
  return c;
}

bool Segmentation::is_person(const Component& c, const PerceptionConfig& config) const {
  return c.area_m2 >= config.min_area_m2 && c.area_m2 <= config.max_area_m2 &&
         c.up_max_m - c.up_min_m >= config.min_extent_m &&
         c.lateral_max_m - c.lateral_min_m <= config.max_width_m;
}

void Segmentation::keep_if_nearest_obstacle(const Component& c, const PerceptionConfig& config) {
  if (c.area_m2 < config.min_obstacle_area_m2) return;
  if (has_obstacle_ && c.nearest_m >= nearest_obstacle_.nearest_m) return;
  nearest_obstacle_ = c;
  has_obstacle_ = true;
}

void Segmentation::relabel(int count, std::uint16_t label) {
  for (int i = 0; i < count; ++i) labels_[queue_[i]] = label;
}

}  // namespace aca::perception
