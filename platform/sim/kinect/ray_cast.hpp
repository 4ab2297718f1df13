#pragma once
// Ray hits for the renderer's primitives. Rays start at the camera centre (the origin of the
// Kinect frame) with direction (x, y, 1), so the ray parameter t of a hit IS its depth z.
// Each caster precomputes what does not depend on the pixel; operator()(x, y) returns the depth
// of the nearest hit in front of the camera, or kMiss. Formulas after Inigo Quilez's
// ray-capsule and ray-capped-cylinder intersections, generalised to unnormalised directions.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace aca::sim {

inline constexpr float kMiss = 1.0e6f;  // same as KinectRenderer::kNoSurfaceM

// Common part: the infinite cylinder around a-b. The quadratic k2 t^2 + 2 k1 t + k0 is
// |ab|^2 * (squared distance of the ray point to the axis - r^2).
struct AxisRay {
  AxisRay(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect, double radius_m) {
    const Eigen::Vector3f a = a_kinect.cast<float>();
    const Eigen::Vector3f ba = (b_kinect - a_kinect).cast<float>();
    ax = a.x(), ay = a.y(), az = a.z();
    bax = ba.x(), bay = ba.y(), baz = ba.z();
    baba = ba.squaredNorm();
    baoa = -ba.dot(a);
    r2 = static_cast<float>(radius_m * radius_m);
    k0 = baba * a.squaredNorm() - baoa * baoa - r2 * baba;
  }
  // Columns [*col0, *col1) of image row y (ray y component) may hit the infinite cylinder:
  // along a row the discriminant k1^2 - k2 k0 is a quadratic in x; when it opens downwards the
  // hits lie between its roots (plus a pixel of margin). Narrows, never widens, the span.
  void narrow_row_span(double y, double fx, double cx, int* col0, int* col1) const {
    const double cb = bay * y + baz;
    const double co = -(ay * y + az);
    const double p = -baba * ax - baoa * bax;
    const double q = baba * co - baoa * cb;
    const double qa = p * p - k0 * (baba - bax * bax);
    if (!(qa < -1e-12)) return;
    const double qb = 2.0 * (p * q + k0 * bax * cb);
    const double qc = q * q - k0 * (baba * (y * y + 1.0) - cb * cb);
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) {
      *col1 = *col0;
      return;
    }
    const double root = std::sqrt(disc);
    const double x_lo = (-qb + root) / (2.0 * qa);  // qa < 0: this is the smaller root
    const double x_hi = (-qb - root) / (2.0 * qa);
    *col0 = std::max(*col0, static_cast<int>(std::floor(x_lo * fx + cx)) - 1);
    *col1 = std::min(*col1, static_cast<int>(std::ceil(x_hi * fx + cx)) + 2);
  }
  float ax, ay, az, bax, bay, baz, baba, baoa, r2, k0;
};

// Sphere of radius^2 r2 centred at c: nearest positive t along (x, y, 1), or kMiss.
inline float hit_sphere(float x, float y, float rdrd, float cx, float cy, float cz, float r2) {
  const float b = -(x * cx + y * cy + cz);  // rd . (origin - c)
  const float c = cx * cx + cy * cy + cz * cz - r2;
  const float h = b * b - rdrd * c;
  if (h < 0.0f) return kMiss;
  const float t = (-b - std::sqrt(h)) / rdrd;
  return t > 0.0f ? t : kMiss;
}

struct CapsuleRay : AxisRay {
  CapsuleRay(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect, double radius_m)
      : AxisRay(a_kinect, b_kinect, radius_m),
        bx(static_cast<float>(b_kinect.x())),
        by(static_cast<float>(b_kinect.y())),
        bz(static_cast<float>(b_kinect.z())) {}
  float operator()(float x, float y) const {
    const float rdrd = x * x + y * y + 1.0f;
    const float bard = bax * x + bay * y + baz;
    const float rdoa = -(ax * x + ay * y + az);
    const float k2 = baba * rdrd - bard * bard;
    const float k1 = baba * rdoa - baoa * bard;
    const float h = k1 * k1 - k2 * k0;
    if (h < 0.0f) return kMiss;  // misses the infinite cylinder, hence the capsule
    bool near_a = az <= bz;      // a ray along the axis hits the nearer end's sphere
    if (k2 > 1e-9f * baba * rdrd) {
      const float t = (-k1 - std::sqrt(h)) / k2;
      const float along = baoa + t * bard;
      if (along > 0.0f && along < baba) return t > 0.0f ? t : kMiss;
      near_a = along <= 0.0f;
    }
    return near_a ? hit_sphere(x, y, rdrd, ax, ay, az, r2) : hit_sphere(x, y, rdrd, bx, by, bz, r2);
  }
  float bx, by, bz;
};

struct CylinderRay : AxisRay {
  using AxisRay::AxisRay;
  float operator()(float x, float y) const {
    const float rdrd = x * x + y * y + 1.0f;
    const float bard = bax * x + bay * y + baz;
    const float rdoa = -(ax * x + ay * y + az);
    const float k2 = baba * rdrd - bard * bard;
    const float k1 = baba * rdoa - baoa * bard;
    float h = k1 * k1 - k2 * k0;
    if (h < 0.0f || !(k2 > 1e-9f * baba * rdrd)) return kMiss;
    h = std::sqrt(h);
    float t = (-k1 - h) / k2;
    const float along = baoa + t * bard;
    if (along <= 0.0f || along >= baba) {  // outside the body: try the flat cap on that side
      t = ((along <= 0.0f ? 0.0f : baba) - baoa) / bard;
      if (!(std::fabs(k1 + k2 * t) < h)) return kMiss;
    }
    return t > 0.0f ? t : kMiss;
  }
};

}  // namespace aca::sim
