#include "firmware/control/safety_inputs.hpp"

namespace aca {

bool input_allows_motion(const hal::DigitalReading* reading, TimeNs now, TimeNs timeout) {
  if (reading == nullptr) return true;
  return reading->valid && reading->active && now - reading->time_ns <= timeout;
}

// The e-stop outranks the enabling device: both at once is an emergency stop.
SafetyInputVerdict judge_safety_inputs(const hal::DigitalReading* enabling,
                                       const hal::DigitalReading* estop, TimeNs now,
                                       TimeNs timeout) {
  SafetyInputVerdict v;
  if (!input_allows_motion(estop, now, timeout)) {
    v.motion_allowed = false;
    v.stop = true;
    const bool lost = !estop->valid || now - estop->time_ns > timeout;
    v.event = lost ? SupervisorEvent::kSafetyInputLost : SupervisorEvent::kEmergencyStop;
    return v;
  }
  if (!input_allows_motion(enabling, now, timeout)) {
    v.motion_allowed = false;
    v.stop = true;
    const bool lost = !enabling->valid || now - enabling->time_ns > timeout;
    v.event = lost ? SupervisorEvent::kSafetyInputLost : SupervisorEvent::kEnablingReleased;
  }
  return v;
}

}  // namespace aca
