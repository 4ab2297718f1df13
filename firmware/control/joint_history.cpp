#include "firmware/control/joint_history.hpp"

namespace aca {

void JointHistory::clear() {
  for (Slot& s : slots_) s.sequence.store(0, std::memory_order_relaxed);
  pushes_.store(0, std::memory_order_release);
}

void JointHistory::push(TimeNs t, const JointVector& q_rad) {
  const std::uint64_t n = pushes_.load(std::memory_order_relaxed);
  Slot& s = slots_[n % kCapacity];
  s.sequence.store(2 * n + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);  // odd before the data
  s.t.store(t, std::memory_order_relaxed);
  for (int j = 0; j < kArmJoints; ++j) {
    s.q_rad[static_cast<std::size_t>(j)].store(q_rad[j], std::memory_order_relaxed);
  }
  s.sequence.store(2 * n + 2, std::memory_order_release);  // the data before even
  pushes_.store(n + 1, std::memory_order_release);
}

bool JointHistory::read(std::uint64_t n, Sample& out) const {
  const Slot& s = slots_[n % kCapacity];
  if (s.sequence.load(std::memory_order_acquire) != 2 * n + 2) return false;
  out.t = s.t.load(std::memory_order_relaxed);
  for (int j = 0; j < kArmJoints; ++j) {
    out.q_rad[j] = s.q_rad[static_cast<std::size_t>(j)].load(std::memory_order_relaxed);
  }
  std::atomic_thread_fence(std::memory_order_acquire);  // the data before the re-check
  return s.sequence.load(std::memory_order_relaxed) == 2 * n + 2;
}

// From the newest sample back to the first one not after t; the pose between it and the one
// after it. Samples the writer overwrote while we walked back count as gone (oldest reached).
// The newest sample itself is gone only when the writer lapped the whole ring meanwhile (the
// reader was preempted for kCapacity periods): then try again from the new newest.
PoseLookup JointHistory::at(TimeNs t, JointVector& q_rad) const {
  constexpr int kAttempts = 4;
  std::uint64_t pushes = 0;
  Sample newer;
  bool found = false;
  for (int attempt = 0; attempt < kAttempts && !found; ++attempt) {
    pushes = pushes_.load(std::memory_order_acquire);
    if (pushes == 0) return PoseLookup::kEmpty;
    found = read(pushes - 1, newer);
  }
  if (!found) return PoseLookup::kEmpty;
  if (t >= newer.t) {
    q_rad = newer.q_rad;
    return PoseLookup::kClampedNewest;
  }
  const std::uint64_t oldest = pushes > kCapacity ? pushes - kCapacity : 0;
  for (std::uint64_t n = pushes - 1; n > oldest; --n) {
    Sample older;
    if (!read(n - 1, older)) break;
    if (older.t <= t) {
      const TimeNs span = newer.t - older.t;
      const double w =
          span > 0 ? static_cast<double>(t - older.t) / static_cast<double>(span) : 1.0;
      q_rad = older.q_rad + w * (newer.q_rad - older.q_rad);
      return PoseLookup::kInterpolated;
    }
    newer = older;
  }
  q_rad = newer.q_rad;
  return PoseLookup::kClampedOldest;
}

}  // namespace aca
