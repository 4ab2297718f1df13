#pragma once
// CiA 301 basics: the predefined connection set (COB-IDs), NMT, SYNC, heartbeat and EMCY frames.
// Pure encode/decode over hal::CanFrame; no state.
#include <cstdint>

#include "hal/can_port.hpp"

namespace aca::canopen {

// Predefined connection set (CiA 301 7.3.5): function code base + node id.
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kSdoTxBase = 0x580;  // server -> client (responses)
inline constexpr std::uint32_t kSdoRxBase = 0x600;  // client -> server (requests)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// NMT states as a node reports them in its heartbeat (CiA 301 7.2.8.3.2.1).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

// node 0 addresses every node.
hal::CanFrame nmt_frame(NmtCommand command, std::uint8_t node);
hal::CanFrame sync_frame();
hal::CanFrame heartbeat_frame(std::uint8_t node, NmtState state);

// The function a received id belongs to, and the node it came from.
enum class Function : std::uint8_t {
  kUnknown,
  kNmt,
  kSync,
  kEmcy,
  kTpdo1,
  kRpdo1,
  kSdoTx,
  kSdoRx,
  kHeartbeat
};
struct CobId {
  Function function = Function::kUnknown;
  std::uint8_t node = 0;
};
CobId classify(const hal::CanFrame& frame);

struct Emcy {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::uint8_t manufacturer[5]{};
};
// Decodes an EMCY frame; false if it is malformed (dlc != 8).
bool decode_emcy(const hal::CanFrame& frame, Emcy& out);
hal::CanFrame emcy_frame(std::uint8_t node, std::uint16_t error_code, std::uint8_t error_register);
// Text of an emergency error code: the exact CiA 301/402 name where we know it, else its class.
const char* emcy_text(std::uint16_t error_code);

// CiA 402 error codes the master acts on.
inline constexpr std::uint16_t kEmcyNoError = 0x0000;
inline constexpr std::uint16_t kEmcyFollowingError = 0x8611;

// Little-endian helpers for frame payloads.
inline std::uint32_t get_le(const hal::CanFrame& f, int offset, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | f.data[static_cast<std::size_t>(offset + i)];
  return v;
}
inline void put_le(hal::CanFrame& f, int offset, int bytes, std::uint32_t v) {
  for (int i = 0; i < bytes; ++i) {
    f.data[static_cast<std::size_t>(offset + i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}

}  // namespace aca::canopen
