#include "firmware/perception/arm_distance.hpp"

#include <algorithm>
#include <cmath>

#include "core/packet_sqrt.hpp"

namespace aca::perception {

void ArmDistance::set(std::span<const Capsule> capsules_base,
                      const Eigen::Isometry3d& base_from_kinect) {
  const Eigen::Isometry3d kinect_from_base = base_from_kinect.inverse();
  count_ = static_cast<int>(std::min<std::size_t>(capsules_base.size(), kMaxArmCapsulesSeen));
  for (int i = 0; i < count_; ++i) {
    const Capsule& c = capsules_base[i];
    const Eigen::Vector3f a = (kinect_from_base * c.a_base_m).cast<float>();
    const Eigen::Vector3f b = (kinect_from_base * c.b_base_m).cast<float>();
    a_kinect_[i] = a;
    axis_kinect_[i] = b - a;
    const float length2 = axis_kinect_[i].squaredNorm();
    inv_length2_[i] = length2 > 1e-12f ? 1.0f / length2 : 0.0f;
    radius_[i] = static_cast<float>(c.radius_m);
  }
}

float ArmDistance::distance(const Eigen::Vector3f& p_kinect) const {
  namespace pk = Eigen::internal;
  return pk::pfirst(distances(pk::pset1<Packet>(p_kinect.x()), pk::pset1<Packet>(p_kinect.y()),
                              pk::pset1<Packet>(p_kinect.z())));
}

// The scalar form's operations in its order in every lane (Eigen sums a Vector3f as x + (y + z);
// std::clamp as two selects; the square root exact).
ArmDistance::Packet ArmDistance::distances(const Packet& x, const Packet& y,
                                           const Packet& z) const {
  namespace pk = Eigen::internal;
  const Packet zero = pk::pset1<Packet>(0.0f), one = pk::pset1<Packet>(1.0f);
  Packet best = pk::pset1<Packet>(1e9f);
  for (int i = 0; i < count_; ++i) {
    const Eigen::Vector3f& a = a_kinect_[i];
    const Eigen::Vector3f& axis = axis_kinect_[i];
    const Packet apx = pk::psub(x, pk::pset1<Packet>(a.x()));
    const Packet apy = pk::psub(y, pk::pset1<Packet>(a.y()));
    const Packet apz = pk::psub(z, pk::pset1<Packet>(a.z()));
    const Packet ux = pk::pset1<Packet>(axis.x()), uy = pk::pset1<Packet>(axis.y()),
                 uz = pk::pset1<Packet>(axis.z());
    const Packet along =
        pk::pmul(pk::padd(pk::pmul(apx, ux), pk::padd(pk::pmul(apy, uy), pk::pmul(apz, uz))),
                 pk::pset1<Packet>(inv_length2_[i]));
    const Packet t = pk::pselect(pk::pcmp_lt(along, zero), zero,
                                 pk::pselect(pk::pcmp_lt(one, along), one, along));
    const Packet qx = pk::psub(apx, pk::pmul(t, ux));
    const Packet qy = pk::psub(apy, pk::pmul(t, uy));
    const Packet qz = pk::psub(apz, pk::pmul(t, uz));
    const Packet axis2 = pk::padd(pk::pmul(qx, qx), pk::padd(pk::pmul(qy, qy), pk::pmul(qz, qz)));
    // A capsule whose axis lies beyond best + radius (with a margin far above float rounding)
    // cannot be nearer: when no lane's can, its square root is skipped, the result is the same.
    const Packet radius = pk::pset1<Packet>(radius_[i]);
    const Packet reach = pk::padd(best, radius);
    const Packet beyond =
        pk::pand(pk::pcmp_lt(zero, reach),
                 pk::pcmp_lt(pk::pmul(pk::pmul(reach, reach), pk::pset1<Packet>(1.001f)), axis2));
    if (!pk::predux_any(pk::pnot(beyond))) continue;
    const Packet d = pk::psub(exact_psqrt(axis2), radius);
    best = pk::pselect(pk::pcmp_lt(d, best), d, best);
  }
  return best;
}

}  // namespace aca::perception
