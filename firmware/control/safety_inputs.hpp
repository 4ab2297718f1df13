#pragma once
// The loop's judgement of its enabling and e-stop inputs (hal/digital_input.hpp), every cycle.
// A pressed e-stop latches FAULT (the drives quick-stop; only a fault reset, with the e-stop
// released, leaves it); a released enabling device stops the arm (SAFE_STOP, resume when held
// again). An input not confirmed within the timeout is lost: FAULT as well, since the controller
// cannot tell a dead relay from a pressed button. Fixed-size, no heap.
#include "core/time.hpp"
#include "firmware/control/supervisor.hpp"
#include "hal/digital_input.hpp"

namespace aca {

struct SafetyInputVerdict {
  bool motion_allowed = true;  // both inputs present, fresh and active (or not configured)
  bool stop = false;           // an event to hand the supervisor
  SupervisorEvent event = SupervisorEvent::kStop;
};

// One input: nullptr (not configured) allows motion.
bool input_allows_motion(const hal::DigitalReading* reading, TimeNs now, TimeNs timeout);

SafetyInputVerdict judge_safety_inputs(const hal::DigitalReading* enabling,
                                       const hal::DigitalReading* estop, TimeNs now,
                                       TimeNs timeout);

}  // namespace aca
