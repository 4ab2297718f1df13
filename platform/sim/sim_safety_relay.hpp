#pragma once
// The simulated cell's safety relay: the enabling device (held) and the e-stop (released),
// confirmed at every step of the cell, as a real relay's periodic status message. Scenario
// faults press the e-stop, release the enabling device, or silence the relay.
#include "core/time.hpp"
#include "hal/digital_input.hpp"

namespace aca::sim {

class SimSafetyRelay {
 public:
  void reset() {
    enabling_.reading = {};
    estop_.reading = {};
  }
  // A silent relay leaves both readings as they were (they age); otherwise both are confirmed.
  void step_to(TimeNs t, bool estop_pressed, bool enabling_released, bool silent) {
    if (silent) return;
    estop_.reading = {true, !estop_pressed, t};
    enabling_.reading = {true, !enabling_released, t};
  }
  hal::DigitalInput& enabling() { return enabling_; }
  hal::DigitalInput& estop() { return estop_; }

 private:
  struct Input final : hal::DigitalInput {
    hal::DigitalReading read() override { return reading; }
    hal::DigitalReading reading;
  };
  Input enabling_;
  Input estop_;
};

}  // namespace aca::sim
