#pragma once
// The stages of one control cycle, in execution order. Each is timed separately.
#include <array>
#include <cstdint>

namespace aca {

enum class Stage : std::uint8_t {
  kReadInputs,    // drain CAN, poll the camera / skeleton sensor
  kPerception,    // depth frame -> skeleton measurement
  kEstimate,      // UKF update / prediction of the human
  kDecide,        // rule table
  kPlan,          // APF step + IK -> joint set-points
  kWriteOutputs,  // CANopen master: SYNC, RPDOs
  kTelemetry,     // record the cycle
  kCount,
};

inline constexpr int kStageCount = static_cast<int>(Stage::kCount);

inline constexpr std::array<const char*, kStageCount> kStageName = {
    "read_inputs", "perception", "estimate", "decide", "plan", "write_outputs", "telemetry",
};

constexpr int index(Stage s) {
  return static_cast<int>(s);
}

}  // namespace aca
