#pragma once
// struct can_frame <-> hal::CanFrame, and SocketCAN error frames -> bus state. Pure functions
// over the Linux structs, so every path runs without a CAN interface.
#include <linux/can.h>

#include <array>
#include <cstdint>

#include "hal/can_port.hpp"

namespace aca::hal::socketcan {

can_frame to_linux(const CanFrame& frame);
// False for error frames (CAN_ERR_FLAG) and for a dlc over 8: they are not data.
bool from_linux(const can_frame& in, CanFrame& out);
// Folds one error frame (can_id has CAN_ERR_FLAG) into the bus status.
void apply_error_frame(const can_frame& error, CanBusStatus& status);

// Receive filters for exactly the ids a CANopen master of these nodes listens to: EMCY
// (0x80 + n), TPDO1 (0x180 + n), SDO response (0x580 + n), heartbeat (0x700 + n); standard ids,
// data frames only.
inline constexpr int kFiltersPerNode = 4;
template <std::size_t N>
std::array<can_filter, N * kFiltersPerNode> master_filters(
    const std::array<std::uint8_t, N>& nodes) {
  std::array<can_filter, N * kFiltersPerNode> out{};
  constexpr canid_t kBases[kFiltersPerNode] = {0x080, 0x180, 0x580, 0x700};
  for (std::size_t n = 0; n < N; ++n) {
    for (int b = 0; b < kFiltersPerNode; ++b) {
      out[n * kFiltersPerNode + static_cast<std::size_t>(b)] = {
          kBases[b] + nodes[n], CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    }
  }
  return out;
}

// What a failed send() means: the tx queue was full (count it, drop the frame: 0) or the port
// is broken (-1).
int classify_send_errno(int error_number);

}  // namespace aca::hal::socketcan
