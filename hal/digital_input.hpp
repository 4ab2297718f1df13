#pragma once
// A safety-related digital input: the enabling device (held = motion allowed) or the emergency
// stop (healthy = released). Non-blocking: read() returns the newest state the backend has, with
// the time it was last confirmed, so the loop can tell a held input from a dead one (the
// backends: the simulated cell's relay, a safety relay's CAN message in hal/socketcan).
#include "core/time.hpp"

namespace aca::hal {

struct DigitalReading {
  bool valid = false;   // anything received since the backend opened
  bool active = false;  // enabling held / e-stop released (the state that allows motion)
  TimeNs time_ns = -1;  // when the backend last confirmed this state (the loop's clock)
};

class DigitalInput {
 public:
  virtual ~DigitalInput() = default;
  virtual DigitalReading read() = 0;
};

}  // namespace aca::hal
