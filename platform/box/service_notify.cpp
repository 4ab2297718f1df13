#include "platform/box/service_notify.hpp"

#include <cstdlib>

#if ACA_WITH_SYSTEMD
#include <systemd/sd-daemon.h>
#endif

namespace aca::box {

#if ACA_WITH_SYSTEMD

ServiceNotifier::ServiceNotifier() {
  listening_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_period_ns_ = static_cast<TimeNs>(usec) * 1000;
}

void ServiceNotifier::ready() { sd_notify(0, "READY=1\nSTATUS=control loop running"); }

void ServiceNotifier::watchdog() {
  if (sd_notify(0, "WATCHDOG=1") > 0) ++pings_;
}

void ServiceNotifier::stopping() { sd_notify(0, "STOPPING=1\nSTATUS=stopping the arm"); }

#else  // a build without libsystemd: never under a service manager that needs telling

ServiceNotifier::ServiceNotifier() = default;
void ServiceNotifier::ready() {}
void ServiceNotifier::watchdog() {}
void ServiceNotifier::stopping() {}

#endif

}  // namespace aca::box
