#pragma once
// The bus log's ring: the control loop pushes every frame it sent or received (no allocation, no
// lock, never blocks: a full ring drops and counts), another thread (or the sim after the
// cycle) drains it to a file. Single producer, single consumer.
#include <array>
#include <atomic>
#include <cstdint>

#include "core/time.hpp"
#include "hal/can_port.hpp"

namespace aca::canlog {

struct CanLogEntry {
  TimeNs time = 0;  // on the port's clock
  hal::CanFrame frame;
  bool tx = false;
};

class CanLogRing {
 public:
  static constexpr std::uint32_t kCapacity =
      8192;  // power of two; ~1.6 s of 13-frame cycles at 4 ms
  static_assert((kCapacity & (kCapacity - 1)) == 0);

  // Producer side. False (and counted) when full.
  bool push(const CanLogEntry& entry);
  // Consumer side. False when empty.
  bool pop(CanLogEntry& out);
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<CanLogEntry, kCapacity> entries_{};
  std::atomic<std::uint32_t> head_{0};  // next to write (producer)
  std::atomic<std::uint32_t> tail_{0};  // next to read (consumer)
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace aca::canlog
