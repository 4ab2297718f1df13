#pragma once
// What the drive master reports as a fault, and when it saw it.
#include <cstdint>

#include "core/time.hpp"

namespace aca {

enum class DriveFaultKind : std::uint8_t {
  kNone,
  kDriveFault,         // statusword fault bit, or an EMCY that is not a warning
  kFollowingError,     // EMCY 0x8611 or statusword bit 13 in CSP
  kHeartbeatLost,      // heartbeat consumer timeout
  kPdoTimeout,         // an operational drive sent no TPDO for heartbeat_timeout_s
  kNodeRestarted,      // boot-up message from a drive that was configured
  kBusOff,             // the CAN controller is bus-off, or the port refused a frame (-1)
  kTxQueueFull,        // the port's tx queue overflowed (ENOBUFS): a cycle's frames were lost
  kBootTimeout,        // no boot-up, or an SDO unanswered after every retry, or boot too slow
  kBootFailed,         // SDO abort, or the drive is not a CiA 402 CSP drive
  kTransitionTimeout,  // a CiA 402 transition did not happen within its timeout
  // Feedback no healthy drive produces: a position outside the joint's range, a jump beyond its
  // speed or acceleration, operation enabled that was never commanded (forged or corrupt TPDOs).
  kImplausibleFeedback,
  kIdentityMismatch,  // 0x1018 vendor id or product code is not the configured drive's
  // Left operation enabled by itself (not quick stop, not fault) while commanded enabled: its
  // power stage is off (STO opened, the drive's own reaction).
  kEnableLost,
};

const char* drive_fault_name(DriveFaultKind kind);

struct DriveFault {
  DriveFaultKind kind = DriveFaultKind::kNone;
  int joint = -1;          // 0..5, or -1 for the bus
  TimeNs detected_at = 0;  // the cycle time (now) of the cycle that saw the evidence
  std::uint32_t code = 0;  // EMCY error code, SDO abort code or statusword, by kind
};

}  // namespace aca
