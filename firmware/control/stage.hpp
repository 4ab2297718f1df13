#pragma once
// The stages of one control cycle, in execution order. Each is timed separately.
#include <array>
#include <cstdint>

namespace aca {

enum class Stage : std::uint8_t {
  kCanDecode,   // drain the CAN port: PDOs, EMCY, heartbeats -> drive feedback and faults
  kSensors,     // poll the camera / skeleton sensor, supervise the streams
  kPerception,  // take the perception task's newest result (its frame time is the task's own)
  kUkf,         // UKF update when a measurement arrived, prediction to now otherwise
  kRules,       // situation assessment and the rule table
  kApf,         // the planner's step (APF or Flacco) except its IK solves, limiter, guard
  kIk,          // the damped-least-squares / CLIK solves inside the planner (SectionTimer)
  kCanEncode,   // CANopen master: SYNC, RPDOs
  kTelemetry,   // record the cycle
  kCount,
};

inline constexpr int kStageCount = static_cast<int>(Stage::kCount);

inline constexpr std::array<const char*, kStageCount> kStageName = {
    "can_decode", "sensors", "perception", "ukf", "rules", "apf", "ik", "can_encode", "telemetry",
};

constexpr int index(Stage s) {
  return static_cast<int>(s);
}

}  // namespace aca
