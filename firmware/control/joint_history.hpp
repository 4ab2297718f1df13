#pragma once
// The arm's measured joints over the last half second, written by the control cycle and read by
// the perception task, which needs the arm's pose at a depth frame's capture time (the robot
// self-filter; a Kinect frame is some tens of ms old when it is processed).
//
// One writer, any number of readers, no waiting, no allocation: a ring of samples, each behind
// its own sequence number (a seqlock per slot). The writer marks the slot odd, stores the sample,
// marks it even; a reader takes the sample only if the slot's sequence is the even value of the
// push it wanted before and after reading, so a sample the writer overwrote meanwhile is never
// mixed into a pose. Every field is a std::atomic (relaxed, ordered by the fences), so there is
// no data race in the C++ sense.
//
// Zero-initialisable (lives in ACA_RT_STATE storage): clear() before the writer starts.
#include <array>
#include <atomic>
#include <cstdint>

#include "core/arm.hpp"
#include "core/time.hpp"

namespace aca {

// How at() found the pose.
enum class PoseLookup : std::uint8_t {
  kEmpty,          // nothing pushed yet (or the writer kept lapping the reader): q untouched
  kInterpolated,   // between two samples around the time
  kClampedNewest,  // the time is after the newest sample: the newest
  kClampedOldest,  // the time is before the oldest sample still held: the oldest
};

class JointHistory {
 public:
  // 128 samples: 0.5 s at the 4 ms period, far more than a frame's age when it is processed.
  static constexpr std::uint32_t kCapacity = 128;

  // Writer side (the control cycle). Times must not decrease.
  void push(TimeNs t, const JointVector& q_rad);
  // Only while no writer or reader runs.
  void clear();

  // Reader side: the joints at time t, linear between the samples around it.
  PoseLookup at(TimeNs t, JointVector& q_rad) const;

 private:
  struct Sample {
    TimeNs t = 0;
    JointVector q_rad = JointVector::Zero();
  };
  struct Slot {
    std::atomic<std::uint64_t> sequence;  // 2n+1 while push n writes, 2n+2 once it is done
    std::atomic<TimeNs> t;
    std::array<std::atomic<double>, kArmJoints> q_rad;
  };
  // Reads push n into out; false when it is no longer (or not yet) in its slot.
  bool read(std::uint64_t n, Sample& out) const;

  std::array<Slot, kCapacity> slots_;
  std::atomic<std::uint64_t> pushes_;  // samples pushed so far
};

}  // namespace aca
