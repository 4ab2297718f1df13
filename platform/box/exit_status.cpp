#include "platform/box/exit_status.hpp"

namespace aca::box {

int exit_status(const report::RunReport& report, bool shutdown_complete) {
  if (report.final_state == "FAULT" || !shutdown_complete) return kExitFault;
  if (report.stop_reason == "camera_lost" || report.stop_reason == "camera_stalled")
    return kExitCameraLost;
  if (report.stop_reason == "deadline_missed") return kExitDeadlineMissed;
  if (report.stop_reason == "invalid_input") return kExitInvalidInput;
  return kExitClean;
}

}  // namespace aca::box
