#include "firmware/control/telemetry.hpp"

#include <cmath>
#include <cstring>

namespace aca {
namespace {

template <typename T>
std::uint64_t fold(std::uint64_t hash, const T& value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (unsigned char b : bytes) {
    hash ^= b;
    hash *= 1099511628211ull;
  }
  return hash;
}

template <typename Array>
bool all_finite(const Array& values) {
  for (const auto v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

bool telemetry_finite(const TelemetryRecord& r) {
  for (const auto& point : r.body_base_m) {
    if (!all_finite(point)) return false;
  }
  return all_finite(r.q_cmd_rad) && all_finite(r.q_meas_rad) && all_finite(r.ee_base_m) &&
         all_finite(r.human_nearest_base_m) && std::isfinite(r.min_separation_m) &&
         std::isfinite(r.approach_speed_mps) && std::isfinite(r.robot_avoid_speed_mps) &&
         std::isfinite(r.protective_distance_m) && std::isfinite(r.true_separation_m);
}

std::uint64_t hash_decided(const TelemetryRecord& r, std::uint64_t hash) {
  // Field by field: struct padding must not enter the hash.
  hash = fold(hash, r.cycle);
  hash = fold(hash, r.time_ns);
  hash = fold(hash, r.state);
  hash = fold(hash, r.action);
  hash = fold(hash, r.rule);
  hash = fold(hash, r.skeleton_seq);
  hash = fold(hash, r.human_tracked);
  hash = fold(hash, r.q_cmd_rad);
  hash = fold(hash, r.q_meas_rad);
  hash = fold(hash, r.ee_base_m);
  hash = fold(hash, r.human_nearest_base_m);
  hash = fold(hash, r.min_separation_m);
  hash = fold(hash, r.approach_speed_mps);
  hash = fold(hash, r.robot_avoid_speed_mps);
  hash = fold(hash, r.protective_distance_m);
  hash = fold(hash, r.replans);
  hash = fold(hash, r.on_path);
  return hash;
}

}  // namespace aca
