#pragma once
// Clock facade. The firmware reads time only through this interface, so the simulation can run
// it on virtual time (lockstep) and the box on CLOCK_MONOTONIC.
#include "core/time.hpp"

namespace aca::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time in ns since the platform's epoch.
  virtual TimeNs now() const = 0;
  // Blocks until now() >= deadline (absolute); returns at once when the deadline has passed.
  virtual void sleep_until(TimeNs deadline) = 0;
};

// Execution-time measurement: always real time, even in the simulation, so that stage timings
// are true CPU figures. Kept apart from Clock because measured times must never feed back into
// control decisions (that would break the simulation's bit-identical replay).
class StopwatchSource {
 public:
  virtual ~StopwatchSource() = default;
  virtual TimeNs ticks_ns() const = 0;
};

}  // namespace aca::hal
