#pragma once
// One record per control cycle, pushed into a static ring and drained off the loop (CSV on the
// sim, a log file on the box). Fields split into what the controller decided (deterministic in
// the simulation: hashed to prove bit-identical replays) and what was measured (execution times).
#include <array>
#include <cstdint>

#include "core/arm.hpp"
#include "core/spsc_ring.hpp"
#include "core/time.hpp"
#include "firmware/control/stage.hpp"

namespace aca {

// The tracked person's points in the telemetry, in this order (TelemetryRecord::body_base_m).
enum class TelemetryBodyPoint : std::uint8_t { kHead, kLeftHand, kRightHand, kTorso };
inline constexpr std::size_t kTelemetryBodyPoints = 4;
inline constexpr std::array<const char*, kTelemetryBodyPoints> kTelemetryBodyPointName = {
    "head", "lhand", "rhand", "torso"};

struct TelemetryRecord {
  // --- decided (deterministic) ---
  std::uint64_t cycle = 0;
  TimeNs time_ns = 0;
  std::uint8_t state = 0;          // SupervisorState
  std::uint8_t action = 0;         // avoidance action of the rule table
  std::uint16_t rule = 0;          // rule that fired
  std::uint32_t skeleton_seq = 0;  // newest measurement used
  std::uint8_t human_tracked = 0;
  std::array<double, kArmJoints> q_cmd_rad{};
  std::array<double, kArmJoints> q_meas_rad{};
  std::array<double, 3> ee_base_m{};
  std::array<double, 3> human_nearest_base_m{};  // the human's point closest to the arm
  double min_separation_m = 0;                   // arm-human distance (negative: no human tracked)
  double approach_speed_mps = 0;                 // human speed along the closest human-robot line
  double robot_avoid_speed_mps = 0;              // the arm's closest point, away from the human
  double protective_distance_m = 0;  // ISO/TS 15066 S_p at this cycle (0: nobody present)
  std::uint32_t replans = 0;         // planner's cumulative avoidance actions
  std::uint8_t on_path = 1;          // following the working path (not avoiding)
  // --- the tracked person for the plots (the paper's Fig. 6: head, hands, torso; zero when not
  // tracked). Not hashed: it is the estimate the decided fields above already follow, and a
  // plotting aid must not change what identifies a replay. Floats: mm resolution is plenty.
  std::array<std::array<float, 3>, kTelemetryBodyPoints> body_base_m{};
  // --- ground truth (the simulation fills it in when it drains the ring; never an input) ---
  double true_separation_m = -1;  // true arm-human surface distance (-1: nobody in the cell)
  // --- measured (not deterministic) ---
  std::array<std::uint32_t, kStageCount> stage_ns{};
  std::uint32_t compute_ns = 0;
};

inline constexpr std::size_t kTelemetryCapacity = 8192;  // 33 s at 250 Hz
using TelemetryRing = SpscRing<TelemetryRecord, kTelemetryCapacity>;

// FNV-1a over the decided fields, folded into a running hash.
std::uint64_t hash_decided(const TelemetryRecord& r, std::uint64_t hash);
// Every real field of the record is finite (the soak's NaN check: a NaN anywhere in the cycle's
// state shows in what it decided or estimated).
bool telemetry_finite(const TelemetryRecord& r);
inline constexpr std::uint64_t kHashSeed = 1469598103934665603ull;

}  // namespace aca
