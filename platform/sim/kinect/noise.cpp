#include "platform/sim/kinect/noise.hpp"

#include <cmath>

namespace aca::sim {

void Xoshiro256::reseed(std::uint64_t seed) {
  for (auto& word : s_) {  // splitmix64: never leaves the state all zero
    seed += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    word = z ^ (z >> 31);
  }
}

namespace {

// Inverse of the standard normal CDF by bisection on erfc (run 4096 times, once).
double normal_quantile(double p) {
  double lo = -10.0;
  double hi = 10.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

NormalTable::NormalTable() {
  std::array<double, kSize> q{};
  double sum_sq = 0.0;
  for (int i = 0; i < kSize; ++i) {
    q[i] = normal_quantile((i + 0.5) / kSize);
    sum_sq += q[i] * q[i];
  }
  const double scale = 1.0 / std::sqrt(sum_sq / kSize);  // symmetric table: mean is exactly 0
  for (int i = 0; i < kSize; ++i) values_[i] = static_cast<float>(q[i] * scale);
}

}  // namespace aca::sim
