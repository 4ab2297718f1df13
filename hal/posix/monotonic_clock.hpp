#pragma once
// The box's clock: CLOCK_MONOTONIC, absolute-deadline sleeps with clock_nanosleep(TIMER_ABSTIME).
#include "hal/clock.hpp"

namespace aca::hal {

class MonotonicClock final : public Clock, public StopwatchSource {
 public:
  TimeNs now() const override;
  void sleep_until(TimeNs deadline) override;
  TimeNs ticks_ns() const override { return now(); }
};

}  // namespace aca::hal
