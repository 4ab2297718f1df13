#pragma once
// Ray hits for the renderer's primitives. Rays start at the camera centre (the origin of the
// Kinect frame) with direction (x, y, 1), so the ray parameter t of a hit IS its depth z.
// Each caster precomputes what does not depend on the pixel; operator()(x, y) returns the depths
// of the nearest hits in front of the camera of a packet of pixels of one row, or kMiss. Formulas
// after Inigo Quilez's ray-capsule and ray-capped-cylinder intersections, generalised to
// unnormalised directions.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "core/packet_sqrt.hpp"

namespace aca::sim {

namespace pk = Eigen::internal;
using RayPacket = pk::packet_traits<float>::type;  // the depths of neighbouring pixels of a row
inline constexpr int kRayLanes = pk::packet_traits<float>::size;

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
  // The quadratic's terms of the rays (x lane by lane, y).
  struct Terms {
    RayPacket rdrd, bard, k2, k1, h;
  };
  Terms terms(const RayPacket& x, float y) const {
    Terms q;
    q.rdrd =
        pk::padd(pk::padd(pk::pmul(x, x), pk::pset1<RayPacket>(y * y)), pk::pset1<RayPacket>(1.0f));
    q.bard =
        pk::padd(pk::padd(pk::pmul(pk::pset1<RayPacket>(bax), x), pk::pset1<RayPacket>(bay * y)),
                 pk::pset1<RayPacket>(baz));
    const RayPacket rdoa = pk::pnegate(
        pk::padd(pk::padd(pk::pmul(pk::pset1<RayPacket>(ax), x), pk::pset1<RayPacket>(ay * y)),
                 pk::pset1<RayPacket>(az)));
    const RayPacket ba2 = pk::pset1<RayPacket>(baba);
    q.k2 = pk::psub(pk::pmul(ba2, q.rdrd), pk::pmul(q.bard, q.bard));
    q.k1 = pk::psub(pk::pmul(ba2, rdoa), pk::pmul(pk::pset1<RayPacket>(baoa), q.bard));
    q.h = pk::psub(pk::pmul(q.k1, q.k1), pk::pmul(q.k2, pk::pset1<RayPacket>(k0)));
    return q;
  }
  // k2 > 1e-9 baba rdrd: the ray is not along the axis.
  RayPacket across(const Terms& q) const {
    return pk::pcmp_lt(pk::pmul(pk::pset1<RayPacket>(1e-9f * baba), q.rdrd), q.k2);
  }
  float ax, ay, az, bax, bay, baz, baba, baoa, r2, k0;
};

// t where positive, else kMiss.
inline RayPacket positive_or_miss(const RayPacket& t) {
  return pk::pselect(pk::pcmp_lt(pk::pset1<RayPacket>(0.0f), t), t, pk::pset1<RayPacket>(kMiss));
}

// A ray of each lane: rdrd = |(x, y, 1)|^2, bard = (b - a) . rd, k2 t^2 + 2 k1 t + k0 the
// infinite cylinder's quadratic (h its discriminant / 4). C++ sums left to right: x*x + y*y + 1
// is (x*x + y*y) + 1 in every lane, as the scalar form this replaced had it (same bits).
struct CapsuleRay : AxisRay {
  CapsuleRay(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect, double radius_m)
      : AxisRay(a_kinect, b_kinect, radius_m),
        bx(static_cast<float>(b_kinect.x())),
        by(static_cast<float>(b_kinect.y())),
        bz(static_cast<float>(b_kinect.z())) {}
  // The depth of kRayLanes neighbouring pixels of row y (x: each lane's ray x), or kMiss; the
  // branches of a ray at a time as selects.
  EIGEN_ALWAYS_INLINE RayPacket operator()(const RayPacket& x, float y) const {
    const Terms q = terms(x, y);
    const RayPacket zero = pk::pset1<RayPacket>(0.0f);
    const RayPacket across_axis = across(q);
    const RayPacket t = pk::pdiv(pk::psub(pk::pnegate(q.k1), exact_psqrt(q.h)), q.k2);
    const RayPacket along = pk::padd(pk::pset1<RayPacket>(baoa), pk::pmul(t, q.bard));
    const RayPacket on_body = pk::pand(
        across_axis,
        pk::pand(pk::pcmp_lt(zero, along), pk::pcmp_lt(along, pk::pset1<RayPacket>(baba))));
    // Off the body the ray meets the sphere of the end it passed; a ray along the axis meets the
    // nearer end's.
    const RayPacket a_nearer = pk::pset1<RayPacket>(az <= bz ? 1.0f : 0.0f);
    const RayPacket near_a =
        pk::pselect(across_axis, pk::pcmp_le(along, zero), pk::pcmp_lt(zero, a_nearer));
    const RayPacket cx = pk::pselect(near_a, pk::pset1<RayPacket>(ax), pk::pset1<RayPacket>(bx));
    const RayPacket cy = pk::pselect(near_a, pk::pset1<RayPacket>(ay), pk::pset1<RayPacket>(by));
    const RayPacket cz = pk::pselect(near_a, pk::pset1<RayPacket>(az), pk::pset1<RayPacket>(bz));
    const RayPacket c = pk::pselect(near_a, pk::pset1<RayPacket>(ca), pk::pset1<RayPacket>(cb));
    // That sphere: b = rd . (origin - centre), hs its discriminant / 4.
    const RayPacket b =
        pk::pnegate(pk::padd(pk::padd(pk::pmul(x, cx), pk::pmul(pk::pset1<RayPacket>(y), cy)), cz));
    const RayPacket hs = pk::psub(pk::pmul(b, b), pk::pmul(q.rdrd, c));
    const RayPacket ts = pk::pdiv(pk::psub(pk::pnegate(b), exact_psqrt(hs)), q.rdrd);
    const RayPacket sphere =
        pk::pselect(pk::pcmp_lt(hs, zero), pk::pset1<RayPacket>(kMiss), positive_or_miss(ts));
    const RayPacket hit = pk::pselect(on_body, positive_or_miss(t), sphere);
    // Missing the infinite cylinder misses the capsule.
    return pk::pselect(pk::pcmp_lt(q.h, zero), pk::pset1<RayPacket>(kMiss), hit);
  }
  float bx, by, bz;
  // |centre|^2 - r^2 of each end's sphere.
  float ca = ax * ax + ay * ay + az * az - r2;
  float cb = bx * bx + by * by + bz * bz - r2;
};

struct CylinderRay : AxisRay {
  using AxisRay::AxisRay;
  // As CapsuleRay's, with flat caps.
  EIGEN_ALWAYS_INLINE RayPacket operator()(const RayPacket& x, float y) const {
    const Terms q = terms(x, y);
    const RayPacket zero = pk::pset1<RayPacket>(0.0f);
    const RayPacket root = exact_psqrt(q.h);
    const RayPacket body_t = pk::pdiv(pk::psub(pk::pnegate(q.k1), root), q.k2);
    const RayPacket along = pk::padd(pk::pset1<RayPacket>(baoa), pk::pmul(body_t, q.bard));
    // Outside the body: the flat cap on that side, if the ray meets it inside the radius.
    const RayPacket below = pk::pcmp_le(along, zero);
    const RayPacket off_body = pk::por(below, pk::pcmp_le(pk::pset1<RayPacket>(baba), along));
    const RayPacket cap = pk::pselect(below, zero, pk::pset1<RayPacket>(baba));
    const RayPacket cap_t = pk::pdiv(pk::psub(cap, pk::pset1<RayPacket>(baoa)), q.bard);
    const RayPacket cap_missed =
        pk::pnot(pk::pcmp_lt(pk::pabs(pk::padd(q.k1, pk::pmul(q.k2, cap_t))), root));
    const RayPacket t = pk::pselect(off_body, cap_t, body_t);
    // A ray along the axis has no body hit (and no cap hit is computed for it).
    const RayPacket missed = pk::por(pk::por(pk::pcmp_lt(q.h, zero), pk::pnot(across(q))),
                                     pk::pand(off_body, cap_missed));
    return pk::pselect(missed, pk::pset1<RayPacket>(kMiss), positive_or_miss(t));
  }
};

}  // namespace aca::sim
