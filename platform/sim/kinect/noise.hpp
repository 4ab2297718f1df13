#pragma once
// The depth noise of the simulated Kinect: a fast deterministic RNG and a table-driven normal
// deviate, cheap enough for one draw per pixel at 30 Hz, 640x480.
//
// Model (Nguyen, Izadi, Lovell 2012, axial noise of the Kinect v1):
//   sigma_z = 1.2 mm + 1.9 mm * (z - 0.4 m)^2 / m^2.
// It is applied in disparity space: the ideal disparity d0 of the true depth gets a normal
// deviate of sigma_d = sigma_z * |dd/dz| = sigma_z / (0.00307 z^2) before rounding to 11 bits, so
// the output has the model's noise to first order and the sensor's quantisation on top.
#include <array>
#include <cstdint>

namespace aca::sim {

// Model standard deviation of the depth noise at range z_m, in metres.
constexpr double kinect_sigma_z_m(double z_m) {
  return 1.2e-3 + 1.9e-3 * (z_m - 0.4) * (z_m - 0.4);
}

// xoshiro256** (Blackman, Vigna), seeded through splitmix64: same seed, same stream.
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

// Standard normal deviates from 12 random bits: the 4096 mid-quantiles of N(0, 1), rescaled to
// unit variance (the tails are cut at 3.5 sigma, irrelevant for a depth image).
class NormalTable {
 public:
  static constexpr int kBits = 12;
  static constexpr int kSize = 1 << kBits;
  NormalTable();
  float operator[](std::uint32_t index12) const { return values_[index12 & (kSize - 1)]; }

 private:
  std::array<float, kSize> values_{};
};

}  // namespace aca::sim
