#include "firmware/safety/segment_distance.hpp"

#include <algorithm>

namespace aca {
namespace {

// Below this squared length a segment is treated as a point (1 nm^2: far below any sensor).
constexpr double kDegenerate2 = 1e-18;

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

}  // namespace

double closest_parameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  if (l2 <= kDegenerate2) return 0.0;
  return clamp01((p - a).dot(d) / l2);
}

SegmentClosest closest_points(const Eigen::Vector3d& a1, const Eigen::Vector3d& b1,
                              const Eigen::Vector3d& a2, const Eigen::Vector3d& b2) {
  const Eigen::Vector3d d1 = b1 - a1, d2 = b2 - a2, r = a1 - a2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kDegenerate2 && e <= kDegenerate2) {
    // Two points.
  } else if (a <= kDegenerate2) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kDegenerate2) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // >= 0; ~0 when parallel
      // Parallel: any s works for the infinite lines; s = 0 and the clamped t below give a pair
      // at the minimum distance (the re-clamp of s handles the segments' overlap ends).
      s = denom > 1e-14 * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  SegmentClosest out;
  out.s = s;
  out.t = t;
  out.p1_base_m = a1 + s * d1;
  out.p2_base_m = a2 + t * d2;
  out.distance_m = (out.p1_base_m - out.p2_base_m).norm();
  return out;
}

}  // namespace aca
