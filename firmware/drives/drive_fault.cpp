#include "firmware/drives/drive_fault.hpp"

namespace aca {

const char* drive_fault_name(DriveFaultKind kind) {
  switch (kind) {
    case DriveFaultKind::kNone:
      return "none";
    case DriveFaultKind::kDriveFault:
      return "drive_fault";
    case DriveFaultKind::kFollowingError:
      return "following_error";
    case DriveFaultKind::kHeartbeatLost:
      return "heartbeat_lost";
    case DriveFaultKind::kPdoTimeout:
      return "pdo_timeout";
    case DriveFaultKind::kNodeRestarted:
      return "node_restarted";
    case DriveFaultKind::kBusOff:
      return "bus_off";
    case DriveFaultKind::kTxQueueFull:
      return "tx_queue_full";
    case DriveFaultKind::kBootTimeout:
      return "boot_timeout";
    case DriveFaultKind::kBootFailed:
      return "boot_failed";
    case DriveFaultKind::kTransitionTimeout:
      return "transition_timeout";
    case DriveFaultKind::kImplausibleFeedback:
      return "implausible_feedback";
    case DriveFaultKind::kIdentityMismatch:
      return "identity_mismatch";
    case DriveFaultKind::kEnableLost:
      return "enable_lost";
  }
  return "unknown";
}

}  // namespace aca
