#pragma once
// Closest points between two segments (base frame), robust for parallel and degenerate
// (zero-length) segments. Ericson, Real-Time Collision Detection (2005), sec. 5.1.9, with the
// parallel case resolved by clamping: any pair returned has the true minimum distance.
#include <Eigen/Core>

namespace aca {

struct SegmentClosest {
  double s = 0.0;  // parameter on segment 1: p1 = a1 + s (b1 - a1), s in [0, 1]
  double t = 0.0;  // parameter on segment 2
  Eigen::Vector3d p1_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p2_base_m = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // |p1 - p2|
};

SegmentClosest closest_points(const Eigen::Vector3d& a1, const Eigen::Vector3d& b1,
                              const Eigen::Vector3d& a2, const Eigen::Vector3d& b2);

// Closest point of segment [a, b] to p: its parameter in [0, 1].
double closest_parameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& p);

}  // namespace aca
