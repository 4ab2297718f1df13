#pragma once
// Kinect v1 raw 11-bit disparity <-> depth along the optical axis (z, mm).
//
// Model: the linear-in-inverse-depth fit by Nicolas Burrus used across the OpenKinect community,
//   z_m = 1 / (kDisparityC0 + kDisparityC1 * d),   kDisparityC0 = 3.33 /m,
//                                                  kDisparityC1 = -0.00307 /m per unit,
// and its inverse d = (1 / z_m - kDisparityC0) / kDisparityC1, rounded to the nearest integer.
// One disparity step spans |dz/dd| = 0.00307 * z^2 m: 3.1 mm at 1 m, 12 mm at 2 m, 28 mm at 3 m,
// 49 mm at 4 m. The model's pole is at d = 1084.7; raw values above kRawMaxValid and the sensor's
// own marker 2047 mean "no reading". The simulator, the fakenect writer and perception all use
// these two functions, so a recording and a live stream convert identically.
#include <cstdint>

namespace aca {

inline constexpr std::uint16_t kRawNoReading = 2047;  // the sensor's "no reading" marker
inline constexpr std::uint16_t kRawMaxValid = 1083;   // last value with a finite depth (~192 m)
inline constexpr double kDisparityC0 = 3.33;          // 1/m
inline constexpr double kDisparityC1 = -0.00307;      // 1/m per disparity unit

// Depth in mm of a raw disparity; 0.0 (no reading) for raw values without a finite depth.
constexpr double raw_to_mm(std::uint16_t raw) {
  if (raw > kRawMaxValid) return 0.0;
  return 1000.0 / (kDisparityC0 + kDisparityC1 * static_cast<double>(raw));
}

// Nearest raw disparity of a depth in mm; kRawNoReading when the depth is not positive or outside
// what 11 bits can express (nearer than 300.3 mm or beyond raw_to_mm(kRawMaxValid)).
constexpr std::uint16_t mm_to_raw(double mm) {
  if (!(mm > 0.0)) return kRawNoReading;
  const double d = (1000.0 / mm - kDisparityC0) / kDisparityC1;
  if (!(d > -0.5) || !(d < kRawMaxValid + 0.5)) return kRawNoReading;
  return static_cast<std::uint16_t>(d + 0.5);
}

}  // namespace aca
