#pragma once
// Virtual time for the lockstep simulation: time moves only when the loop sleeps, so a 60 s
// scenario runs as fast as the host computes it and replays bit-identically.
#include "hal/clock.hpp"

namespace aca::sim {

class VirtualClock final : public hal::Clock {
 public:
  TimeNs now() const override { return now_; }
  void sleep_until(TimeNs deadline) override {
    if (deadline > now_) now_ = deadline;
  }
  void reset(TimeNs t = 0) { now_ = t; }

 private:
  TimeNs now_ = 0;
};

}  // namespace aca::sim
