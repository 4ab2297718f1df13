#pragma once
// Euler angles -> quaternion -> direction cosine matrix, the paper's eq. 17-19 (Diebel 2006).
// theta = [phi, Gamma, psi] = roll about x0, pitch about y0, yaw about z0; eq. 17 is the
// quaternion of R = Rz(psi) Ry(Gamma) Rx(phi). Eq. 19 as printed has a typo in its (3,3) entry
// (q0^2 - q1^2 - q2^2 - q3^2); the unit-quaternion matrix has q0^2 - q1^2 - q2^2 + q3^2, used here
// (a test checks the result against Eigen's AngleAxis composition).
#include <Eigen/Core>
#include <cmath>

namespace aca::tracking {

// Sines and cosines of the half angles phi/2, Gamma/2, psi/2.
struct HalfAngles {
  double s[3];
  double c[3];
};

inline HalfAngles half_angles(const Eigen::Vector3d& theta) {
  HalfAngles h;
  for (int k = 0; k < 3; ++k) {
    h.s[k] = std::sin(0.5 * theta(k));
    h.c[k] = std::cos(0.5 * theta(k));
  }
  return h;
}

// sin and cos of a small angle by their Taylor series to b^11 / b^12, std::sin/cos beyond
// kSmallAngle. At |b| <= 0.25 rad the truncation is below 3e-18 (a twentieth of an ulp of 0.25), so
// the result equals the library's to rounding; the UKF's sigma pairs (b = dt * delta / 2, a few
// hundredths of a radian) take this path about two thousand times a step, at a fifth of the cost.
inline constexpr double kSmallAngle = 0.25;
inline void small_angle_sincos(double b, double& s, double& c) {
  if (!(std::fabs(b) <= kSmallAngle)) {
    s = std::sin(b);
    c = std::cos(b);
    return;
  }
  constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880,
                   s11 = -1.0 / 39916800;
  constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320,
                   c10 = -1.0 / 3628800, c12 = 1.0 / 479001600;
  const double b2 = b * b;
  s = b + b * b2 * (s3 + b2 * (s5 + b2 * (s7 + b2 * (s9 + b2 * s11))));
  c = 1.0 + b2 * (c2 + b2 * (c4 + b2 * (c6 + b2 * (c8 + b2 * (c10 + b2 * c12)))));
}

// Eq. 17.
inline Eigen::Vector4d quaternion_from_half_angles(const HalfAngles& h) {
  const double sf = h.s[0], cf = h.c[0], sg = h.s[1], cg = h.c[1], sp = h.s[2], cp = h.c[2];
  return {cf * cg * cp + sf * sg * sp, sf * cg * cp - cf * sg * sp, cf * sg * cp + sf * cg * sp,
          cf * cg * sp - sf * sg * cp};
}

// Eq. 19 (with the corrected (3,3) entry). q = [q0 (scalar), q1, q2, q3], unit norm (eq. 18).
inline Eigen::Matrix3d dcm_from_quaternion(const Eigen::Vector4d& q) {
  const double q0 = q(0), q1 = q(1), q2 = q(2), q3 = q(3);
  Eigen::Matrix3d r;
  r << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q0 * q2 + q1 * q3),
      2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
      2 * (q1 * q3 - q0 * q2), 2 * (q0 * q1 + q2 * q3), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  return r;
}

inline Eigen::Matrix3d rotation_from_euler(const Eigen::Vector3d& theta) {
  return dcm_from_quaternion(quaternion_from_half_angles(half_angles(theta)));
}

}  // namespace aca::tracking
