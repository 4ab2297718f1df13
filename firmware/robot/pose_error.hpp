#pragma once
// Pose errors shared by the IK and the path tests.
#include <Eigen/Geometry>
#include <cmath>

namespace aca {

// Rotation vector (axis * angle, base frame, angle in [0, pi]) that turns `actual` into `desired`:
// desired = AngleAxis(e) * actual. Exact log map, so the angle is the true orientation error.
inline Eigen::Vector3d orientation_error(const Eigen::Quaterniond& desired,
                                         const Eigen::Quaterniond& actual) {
  Eigen::Quaterniond e = desired * actual.conjugate();
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();
  const double s = e.vec().norm();
  if (s < 1e-12) return 2.0 * e.vec();  // small-angle limit of the log map
  return (2.0 * std::atan2(s, e.w()) / s) * e.vec();
}

}  // namespace aca
