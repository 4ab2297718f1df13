#pragma once
// Verdicts on the loop's inputs that the loop acts on and the fault campaign reads as evidence
// (platform/campaign): one function for both.
#include "core/skeleton.hpp"

namespace aca {

// Every joint the measurement says it sees has a finite position. A sensor that reports a seen
// joint at no place is broken (the loop stops on it: SAFE_STOP invalid_input), whatever the UKF
// would make of the rest (it drops such a joint).
inline bool seen_joints_finite(const SkeletonMeasurement& m) {
  if (!m.person_detected) return true;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (m.visible[j] && !m.joint_kinect_m[j].allFinite()) return false;
  }
  return true;
}

}  // namespace aca
