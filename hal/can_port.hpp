#pragma once
// CAN port facade: classic CAN (8 data bytes), non-blocking, fixed-size frames, return codes and
// no exceptions. Modelled on the idea of ArduPilot's CANIface: send/receive return 1 (done),
// 0 (nothing to do / would block) or -1 (error).
#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace aca::hal {

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit standard identifier (29-bit when extended)
  std::uint8_t dlc = 0;  // 0..8
  bool extended = false;
  bool rtr = false;
  std::array<std::uint8_t, 8> data{};
};

struct CanRxFrame {
  CanFrame frame;
  TimeNs rx_time = 0;  // receive timestamp on the port's clock (kernel timestamp on SocketCAN)
};

enum class BusState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff };

struct CanBusStatus {
  BusState state = BusState::kErrorActive;
  std::uint32_t tx_queue_full_count = 0;  // sends refused because the tx queue was full
  std::uint32_t rx_overrun_count = 0;     // frames lost on receive
  std::uint32_t error_frame_count = 0;
  std::uint32_t restart_count = 0;  // controller restarts after bus-off
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  // 1: queued; 0: tx queue full (counted, never spun on); -1: port error (bus-off, closed).
  virtual int send(const CanFrame& frame) = 0;
  // 1: a frame was written to out; 0: none waiting; -1: port error.
  virtual int receive(CanRxFrame& out) = 0;
  virtual CanBusStatus status() const = 0;
};

}  // namespace aca::hal
