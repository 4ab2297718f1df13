#pragma once
// The service manager's side of `aca run` under systemd (packaging/aca.service, Type=notify):
// READY once the loop runs, a watchdog ping while the loop keeps cycling, STOPPING on the way
// out. A controller whose loop hangs stops pinging; systemd then kills it (WatchdogSec), and
// the drives, no longer hearing the master's heartbeat, quick-stop. Outside systemd (no
// NOTIFY_SOCKET) every call is a no-op.
#include <cstdint>

#include "core/time.hpp"

namespace aca::box {

class ServiceNotifier {
 public:
  ServiceNotifier();
  // Whether systemd (or anything that set NOTIFY_SOCKET) listens.
  bool under_service_manager() const { return listening_; }
  // The watchdog's period (WatchdogSec); 0 when systemd asks for none.
  TimeNs watchdog_period() const { return watchdog_period_ns_; }
  void ready();
  void watchdog();
  void stopping();
  // How often a ping went out (for the tests and the report).
  std::uint64_t pings() const { return pings_; }

 private:
  bool listening_ = false;
  TimeNs watchdog_period_ns_ = 0;
  std::uint64_t pings_ = 0;
};

}  // namespace aca::box
