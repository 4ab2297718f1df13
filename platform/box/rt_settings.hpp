#pragma once
// Real-time settings of the control thread on the box: SCHED_FIFO priority, CPU affinity and
// locked memory. Each is tried; whatever the kernel refuses is reported plainly, once, and the
// loop runs best-effort.
#include <string>

#include "firmware/control/config.hpp"

namespace aca::box {

struct RtReport {
  bool memory_locked = false;
  bool fifo_scheduled = false;
  bool cpu_pinned = false;
  std::string refused;  // one line per refused setting, empty when all were granted
};

// mlockall(MCL_CURRENT | MCL_FUTURE): process-wide, call once at boot.
void lock_memory(RtReport& report);
// SCHED_FIFO and affinity for the calling thread (call it first thing on the control thread).
void apply_thread_settings(const RtConfig& config, RtReport& report);

}  // namespace aca::box
