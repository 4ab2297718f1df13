#include "platform/canlog/can_log_ring.hpp"

namespace aca::canlog {

bool CanLogRing::push(const CanLogEntry& entry) {
  const std::uint32_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) == kCapacity) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  entries_[head & (kCapacity - 1)] = entry;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

bool CanLogRing::pop(CanLogEntry& out) {
  const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  out = entries_[tail & (kCapacity - 1)];
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

}  // namespace aca::canlog
