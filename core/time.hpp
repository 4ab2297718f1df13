#pragma once
// Time base of the firmware: integer nanoseconds on a monotonic clock whose epoch is the
// platform's (boot on the box, scenario start in the simulation). Integers, not doubles, so that
// a simulated run is bit-identical and long runs do not lose resolution.
#include <cstdint>

namespace aca {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerUs = 1'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerS = 1'000'000'000;

constexpr double to_seconds(TimeNs t) {
  return static_cast<double>(t) * 1e-9;
}
constexpr double to_microseconds(TimeNs t) {
  return static_cast<double>(t) * 1e-3;
}
constexpr TimeNs from_seconds(double s) {
  return static_cast<TimeNs>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace aca
