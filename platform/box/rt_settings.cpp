#include "platform/box/rt_settings.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace aca::box {

void lock_memory(RtReport& report) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    report.memory_locked = true;
  } else {
    report.refused += std::string("mlockall refused (") + std::strerror(errno) +
                      "): pages may fault during the loop\n";
  }
}

void apply_thread_settings(const RtConfig& config, RtReport& report) {
  sched_param param{};
  param.sched_priority = config.priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc == 0) {
    report.fifo_scheduled = true;
  } else {
    report.refused += std::string("SCHED_FIFO priority ") + std::to_string(config.priority) +
                      " refused (" + std::strerror(rc) + "): running SCHED_OTHER, best-effort\n";
  }
  if (config.cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(config.cpu, &set);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc == 0) {
    report.cpu_pinned = true;
  } else {
    report.refused +=
        "pinning to CPU " + std::to_string(config.cpu) + " refused (" + std::strerror(rc) + ")\n";
  }
}

}  // namespace aca::box
