#pragma once
// The simulated skeleton sensor: a camera backend that delivers 15-joint skeletons directly, at
// the Kinect's 30 Hz, from the simulated humans' true joints plus Kinect-like noise. Tests of
// tracking and decision use it to take perception out of the loop. Faults from the scenario:
// dropout (nothing new arrives), NaN joint.
#include <cstdint>

#include "hal/skeleton_sensor.hpp"

namespace aca::sim {

class SimSkeletonSensor final : public hal::SkeletonSensor {
 public:
  static constexpr TimeNs kFramePeriod = kNsPerS / 30;

  // first_frame: the time of the first capture.
  void reset(std::uint64_t seed, TimeNs first_frame = 0);
  // Produces a measurement when one is due at time t. truth == nullptr: nobody in view.
  void step_to(TimeNs t, const SkeletonMeasurement* truth);
  bool latest(SkeletonMeasurement& out) override;

  void set_dropout(bool on) { dropout_ = on; }
  void set_nan_joint(int joint) { nan_joint_ = joint; }  // -1 = none

 private:
  SkeletonMeasurement latest_;
  bool has_latest_ = false;
  TimeNs next_frame_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t rng_ = 1;
  bool dropout_ = false;
  int nan_joint_ = -1;
};

}  // namespace aca::sim
