#pragma once
// The cyclic PDOs of CSP (the mapping boot_plan.cpp writes into every drive):
//   RPDO1 (0x200 + node, 6 bytes): controlword 0x6040 (u16), target position 0x607A (i32)
//   TPDO1 (0x180 + node, 6 bytes): statusword 0x6041 (u16), position actual 0x6064 (i32)
// Velocity actual 0x606C (i32) does not fit beside them in 8 bytes: the master differentiates
// the position over the SYNC period instead (docs/drives.md).
#include <cstdint>

#include "hal/can_port.hpp"

namespace aca::canopen {

inline constexpr std::uint8_t kRpdo1Bytes = 6;
inline constexpr std::uint8_t kTpdo1Bytes = 6;

struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int32_t target_counts = 0;
};
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
};

hal::CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo);
hal::CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo);
// False on a malformed frame (dlc other than the mapped length, RTR).
bool decode_rpdo1(const hal::CanFrame& frame, Rpdo1& out);
bool decode_tpdo1(const hal::CanFrame& frame, Tpdo1& out);

}  // namespace aca::canopen
