#pragma once
// The CiA 301 communication objects and SDO abort codes that the master configures and the
// simulated drive serves: one spelling of the specification's numbers for both sides (the
// CiA 402 device-profile objects are in cia402.hpp). Each side's behaviour stays its own.
#include <cstdint>

namespace aca::canopen {

inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kDeviceName = 0x1008;         // visible string (> 4 bytes)
inline constexpr std::uint16_t kHeartbeatConsumer = 0x1016;  // sub 1: node << 16 | time in ms
inline constexpr std::uint16_t kHeartbeatProducer = 0x1017;
inline constexpr std::uint16_t kIdentity = 0x1018;  // sub 1 vendor id, sub 2 product code
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;  // CiA 402
inline constexpr std::uint16_t kQuickStopOption = 0x605A;        // CiA 402
inline constexpr std::uint16_t kRpdo1Comm = 0x1400;  // sub 1 COB-ID, sub 2 transmission type
inline constexpr std::uint16_t kRpdo1Map = 0x1600;   // sub 0 count, subs 1.. mapping entries
inline constexpr std::uint16_t kTpdo1Comm = 0x1800;
inline constexpr std::uint16_t kTpdo1Map = 0x1A00;
inline constexpr std::uint8_t kTransmissionSyncEvery1 = 1;  // synchronous, every SYNC
inline constexpr std::uint8_t kTransmissionEventDriven = 255;
inline constexpr std::uint32_t kPdoCobIdInvalid = 0x80000000u;  // COB-ID bit 31: PDO off

// Mapping entry: index << 16 | sub << 8 | bit length (CiA 301 7.4.8.2).
constexpr std::uint32_t pdo_map_entry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return static_cast<std::uint32_t>(index) << 16 | static_cast<std::uint32_t>(sub) << 8 | bits;
}

// SDO abort codes (CiA 301, table 22).
inline constexpr std::uint32_t kSdoAbortToggle = 0x05030000;
inline constexpr std::uint32_t kSdoAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kSdoAbortBadCommand = 0x05040001;
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kSdoAbortCannotMap = 0x06040041;
inline constexpr std::uint32_t kSdoAbortPdoTooLong = 0x06040042;
inline constexpr std::uint32_t kSdoAbortLength = 0x06070010;
inline constexpr std::uint32_t kSdoAbortNoSub = 0x06090011;
inline constexpr std::uint32_t kSdoAbortInvalidValue = 0x06090030;
inline constexpr std::uint32_t kSdoAbortDeviceState = 0x08000022;

}  // namespace aca::canopen
