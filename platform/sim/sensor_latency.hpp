#pragma once
// When a simulated sensor's frame reaches the host: its capture time plus an end-to-end latency
// (exposure, the device's own processing, USB transfer, the driver), drawn per frame from the
// run's seed, and never before the frame captured before it (USB delivers in order). The
// controller only ever learns a frame's capture time, as libfreenect gives it; the latency is
// the cell's truth (defaults and sources: docs/kinect_sim.md, "Latency").
//
// FramesInFlight holds what has been captured and not yet delivered: a fixed-capacity FIFO, so
// the cell allocates nothing while it runs.
#include <array>
#include <cstdint>

#include "core/time.hpp"
#include "platform/sim/kinect/noise.hpp"

namespace aca::sim {

// Kinect v1, capture to host (docs/kinect_sim.md, "Latency", for the sources).
inline constexpr double kKinectSkeletonLatencyMs = 146.0;
inline constexpr double kKinectDepthLatencyMs = 100.0;
inline constexpr double kKinectLatencyJitterMs = 8.0;

struct LatencySpec {
  TimeNs mean_ns = 0;
  TimeNs jitter_ns = 0;  // 1 sigma of a normal spread, clipped at kClipSigmas
  static constexpr double kClipSigmas = 3.0;
  TimeNs max_ns() const { return mean_ns + static_cast<TimeNs>(kClipSigmas * jitter_ns); }
};

class DeliveryDelay {
 public:
  void reset(std::uint64_t seed, const LatencySpec& spec);
  // The time the frame captured at `capture` becomes available to the host.
  TimeNs available_at(TimeNs capture);

 private:
  double normal();
  Xoshiro256 rng_;
  LatencySpec spec_;
  TimeNs last_available_ = 0;
  bool any_ = false;
};

// Frames (or whatever stands for them) captured and not yet delivered, oldest first.
template <class T, int kCapacity>
class FramesInFlight {
 public:
  static constexpr int capacity() { return kCapacity; }
  void clear() { count_ = 0; }
  bool full() const { return count_ == kCapacity; }
  bool empty() const { return count_ == 0; }
  // False (and nothing stored) when full: the caller drops the frame, as a saturated link does.
  bool push(const T& item, TimeNs available_at) {
    if (full()) return false;
    entries_[static_cast<std::size_t>((head_ + count_) % kCapacity)] = Entry{item, available_at};
    ++count_;
    return true;
  }
  // The oldest frame if it has arrived by `now`.
  bool pop_arrived(TimeNs now, T& out) {
    if (empty() || entries_[static_cast<std::size_t>(head_)].available_at > now) return false;
    out = entries_[static_cast<std::size_t>(head_)].item;
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }
  template <class Fn>
  void for_each(const Fn& fn) const {
    for (int i = 0; i < count_; ++i)
      fn(entries_[static_cast<std::size_t>((head_ + i) % kCapacity)].item);
  }

 private:
  struct Entry {
    T item{};
    TimeNs available_at = 0;
  };
  std::array<Entry, kCapacity> entries_{};
  int head_ = 0;
  int count_ = 0;
};

}  // namespace aca::sim
