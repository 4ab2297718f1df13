#pragma once
// Foreground cells -> connected components (4-neighbourhood on the cell grid) whose neighbouring
// depths are continuous, each summarised by the statistics the person tests need. Components
// pass as person candidates when their visible area, their extent along up and their width are a
// person's; the others are noise, furniture moved into view, a piece of a person the arm cuts
// off (the nearest of those at least a hand's area is kept for safety), or too small to matter.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "firmware/perception/grid_rays.hpp"
#include "firmware/perception/perception_config.hpp"
#include "firmware/perception/perception_grid.hpp"

namespace aca::perception {

inline constexpr int kMaxCandidates = 8;
inline constexpr std::uint8_t kCellBackground = 0;
inline constexpr std::uint8_t kCellForeground = 1;
inline constexpr std::uint8_t kCellRobot = 2;  // foreground removed by the self-filter

struct BodyFrame {          // axes the tests and the skeleton use, Kinect frame, unit vectors
  Eigen::Vector3f up;       // against gravity
  Eigen::Vector3f lateral;  // horizontal, towards camera +x
  Eigen::Vector3f forward;  // horizontal, away from the camera
};

struct Component {
  std::uint16_t label = 0;  // value of its cells in Segmentation::labels()
  int cells = 0;
  float area_m2 = 0.0f;
  Eigen::Vector3f centroid_kinect_m = Eigen::Vector3f::Zero();
  float up_min_m = 0.0f, up_max_m = 0.0f;  // extent along BodyFrame::up (of the points)
  float lateral_min_m = 0.0f, lateral_max_m = 0.0f;
  int row_min = 0, row_max = 0;  // grid rows: touching 0 / kGridHeight-1 means cut off
  float nearest_m = 0.0f;        // min distance of its points to the arm (ArmDistance)
  Eigen::Vector3f nearest_kinect_m = Eigen::Vector3f::Zero();
};

class Segmentation {
 public:
  // depth_mm: cell depths; mask: kCellForeground where a cell may belong to a person;
  // arm_distance_m: per foreground cell, its distance to the arm. Returns the candidates found.
  int run(const std::array<std::uint16_t, kGridCells>& depth_mm,
          const std::array<std::uint8_t, kGridCells>& mask,
          const std::array<float, kGridCells>& arm_distance_m, const GridRays& rays,
          const KinectIntrinsics& intrinsics, const BodyFrame& body, const PerceptionConfig& config);

  int candidates() const { return candidates_; }
  // Of the components that are no person but at least min_obstacle_area_m2: the one nearest the
  // arm (valid == false: none). Part of a person the arm cuts off is such a component.
  const Component& nearest_obstacle() const { return nearest_obstacle_; }
  bool has_obstacle() const { return has_obstacle_; }
  const Component& candidate(int i) const { return components_[i]; }
  // Per cell: 0 (not foreground), kNoise (a rejected component) or a candidate's label 1..8.
  const std::array<std::uint16_t, kGridCells>& labels() const { return labels_; }
  static constexpr std::uint16_t kNoise = 0xffff;

 private:
  Component flood(int seed, std::uint16_t label, const std::array<std::uint16_t, kGridCells>& depth,
                  const std::array<std::uint8_t, kGridCells>& mask,
                  const std::array<float, kGridCells>& arm_distance_m, const GridRays& rays,
                  const KinectIntrinsics& intrinsics, const BodyFrame& body,
                  const PerceptionConfig& config);
  bool is_person(const Component& c, const PerceptionConfig& config) const;
  void relabel(int count, std::uint16_t label);
  void keep_if_nearest_obstacle(const Component& c, const PerceptionConfig& config);

  std::array<std::uint16_t, kGridCells> labels_;
  std::array<std::int32_t, kGridCells> queue_;
  std::array<Component, kMaxCandidates> components_;
  int candidates_;
  Component nearest_obstacle_;
  bool has_obstacle_;
};

}  // namespace aca::perception
