#pragma once
// A sensor that delivers skeletons directly (the simulated skeleton sensor, or perception running
// on its own thread). The control cycle polls it; a new sequence number means a new measurement.
#include "core/skeleton.hpp"

namespace aca::hal {

class SkeletonSensor {
 public:
  virtual ~SkeletonSensor() = default;
  // Copies the newest measurement into out; false when none has arrived yet.
  virtual bool latest(SkeletonMeasurement& out) = 0;
};

}  // namespace aca::hal
