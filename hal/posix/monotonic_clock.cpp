#include "hal/posix/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace aca::hal {

TimeNs MonotonicClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::sleep_until(TimeNs deadline) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline % kNsPerS);
  // Restart after signals: the deadline is absolute, so a restart never drifts.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace aca::hal
