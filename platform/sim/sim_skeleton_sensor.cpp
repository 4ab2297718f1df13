#include "platform/sim/sim_skeleton_sensor.hpp"

#include <limits>

namespace aca::sim {

void SimSkeletonSensor::reset(std::uint64_t seed, TimeNs first_frame) {
  *this = SimSkeletonSensor{};
  next_frame_ = first_frame;
  rng_ = seed == 0 ? 0x9E3779B97F4A7C15ull : seed;
}

void SimSkeletonSensor::step_to(TimeNs t, const SkeletonMeasurement* truth) {
  if (t < next_frame_) return;
  const TimeNs capture = next_frame_;
  next_frame_ += kFramePeriod;
  if (dropout_) return;
  SkeletonMeasurement m;
  if (truth != nullptr) m = *truth;
  m.time_ns = capture;
  m.sequence = ++sequence_;
  m.person_detected = truth != nullptr && truth->person_detected;
  if (nan_joint_ >= 0 && nan_joint_ < kJointCount && m.person_detected) {
    m.joint_kinect_m[static_cast<std::size_t>(nan_joint_)].x() =
        std::numeric_limits<double>::quiet_NaN();
  }
  latest_ = m;
  has_latest_ = true;
}

bool SimSkeletonSensor::latest(SkeletonMeasurement& out) {
  if (!has_latest_) return false;
  out = latest_;
  return true;
}

}  // namespace aca::sim
