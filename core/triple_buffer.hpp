#pragma once
// Lock-free single-producer single-consumer triple buffer. The producer fills its back slot and
// publishes it by swapping it with the middle slot; the consumer takes the middle slot (when a
// newer one was published) by swapping it with its front slot. Neither side ever waits, the
// producer never overwrites the slot the consumer is reading, and no memory is allocated: the
// three slots live in the object (make it static: a DepthFrame slot is 600 KB).
//
// Zero-initialisable (usable as ACA_RT_STATE): call reset() before the producer starts. Used for
// the freenect backend's frames (hal/freenect) and for perception's mailbox to the control loop
// (firmware/control/perception_task.hpp).
#include <array>
#include <atomic>
#include <cstdint>

namespace aca {

template <typename T>
class TripleBuffer {
 public:
  // Not thread-safe: only while neither side runs.
  void reset() {
    back_ = 0;
    middle_.store(1, std::memory_order_relaxed);
    front_ = 2;
    has_front_ = false;
  }

  // Producer side: the slot to fill next, then publish() it.
  T& back() { return slots_[back_]; }
  const T& back() const { return slots_[back_]; }
  void publish() {
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  // Consumer side: the newest published slot, or nullptr before the first publish(). The slot
  // stays untouched by the producer until the next call.
  const T* acquire() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) != 0) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndexMask;
      has_front_ = true;
    }
    return has_front_ ? &slots_[front_] : nullptr;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh =
      0x4;  // middle slot holds a frame the consumer has not seen

  std::array<T, 3> slots_;
  std::uint8_t back_;                 // producer-owned
  std::atomic<std::uint8_t> middle_;  // shared: index | kFresh
  std::uint8_t front_;                // consumer-owned
  bool has_front_;
};

}  // namespace aca
