#include "firmware/control/safety_inputs.hpp"

namespace aca {

InputState input_state(const hal::DigitalReading& r, TimeNs since, TimeNs now, TimeNs timeout) {
  const TimeNs confirmed = r.valid ? r.time_ns : since;
  if (now - confirmed > timeout) return InputState::kLost;
  if (!r.valid) return InputState::kPending;
  return r.active ? InputState::kActive : InputState::kInactive;
}

namespace {

// One input's share of the verdict; false when it decided a stop.
bool judge_one(const hal::DigitalReading* r, SupervisorEvent released, TimeNs since, TimeNs now,
               TimeNs timeout, SafetyInputVerdict& v) {
  if (r == nullptr) return true;
  const InputState s = input_state(*r, since, now, timeout);
  if (s == InputState::kActive) return true;
  v.motion_allowed = false;
  if (s == InputState::kPending) return true;
  v.stop = true;
  v.event = s == InputState::kLost ? SupervisorEvent::kSafetyInputLost : released;
  return false;
}

}  // namespace

SafetyInputVerdict judge_safety_inputs(const hal::DigitalReading* enabling,
                                       const hal::DigitalReading* estop, TimeNs since, TimeNs now,
                                       TimeNs timeout) {
  SafetyInputVerdict v;
  if (judge_one(estop, SupervisorEvent::kEmergencyStop, since, now, timeout, v)) {
    judge_one(enabling, SupervisorEvent::kEnablingReleased, since, now, timeout, v);
  }
  return v;
}

}  // namespace aca
