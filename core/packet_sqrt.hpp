#pragma once
// Correctly rounded square roots of an Eigen float packet, the same bits as std::sqrt lane by
// lane. Eigen's psqrt is an approximation under EIGEN_FAST_MATH (its default): packet code that
// must give the scalar form's results (the model fit, the renderer's ray casts) cannot use it.
#include <Eigen/Core>
#include <array>
#include <cmath>

namespace aca {

template <class Packet>
inline Packet exact_psqrt(const Packet& x) {
  namespace pk = Eigen::internal;
  constexpr int kWidth = pk::unpacket_traits<Packet>::size;
  std::array<float, kWidth> lanes;
  pk::pstoreu(lanes.data(), x);
  for (float& v : lanes) v = std::sqrt(v);
  return pk::ploadu<Packet>(lanes.data());
}

#if defined(EIGEN_VECTORIZE_SSE)
// sqrtps is IEEE-exact, as sqrtss is: one instruction instead of four and a store-forwarding
// stall.
inline Eigen::internal::Packet4f exact_psqrt(const Eigen::internal::Packet4f& x) {
  return _mm_sqrt_ps(x);
}
#endif

}  // namespace aca
