#pragma once
// The loop's judgement of its enabling and e-stop inputs (hal/digital_input.hpp), every cycle.
// A pressed e-stop latches FAULT (the drives quick-stop; only a fault reset, with the e-stop
// released, leaves it); a released enabling device stops the arm (SAFE_STOP, resume when held
// again). An input not confirmed within the timeout is lost: FAULT as well, since the controller
// cannot tell a dead relay from a pressed button. Before its first message an input is pending
// (no motion, no stop) for one timeout after boot. Fixed-size, no heap.
#include "core/time.hpp"
#include "firmware/control/supervisor.hpp"
#include "hal/digital_input.hpp"

namespace aca {

enum class InputState : std::uint8_t { kActive, kInactive, kPending, kLost };

// One input's state now; since: when the loop began to expect it (its boot).
InputState input_state(const hal::DigitalReading& r, TimeNs since, TimeNs now, TimeNs timeout);

struct SafetyInputVerdict {
  bool motion_allowed = true;  // every wired input active
  bool stop = false;           // an event to hand the supervisor
  SupervisorEvent event = SupervisorEvent::kStop;
};

// nullptr: that input is not wired (it allows motion). The e-stop outranks the enabling device.
SafetyInputVerdict judge_safety_inputs(const hal::DigitalReading* enabling,
                                       const hal::DigitalReading* estop, TimeNs since, TimeNs now,
                                       TimeNs timeout);

}  // namespace aca
