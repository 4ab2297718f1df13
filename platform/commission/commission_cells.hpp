#pragma once
// The two cells aca commission runs against: the simulated cell's drives on virtual time
// (drives.bus.backend = "sim": testable here) and the box's SocketCAN bus in real time.
#include <optional>
#include <string>

#include "hal/posix/monotonic_clock.hpp"
#include "hal/socketcan/can_relay_inputs.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "platform/commission/commissioner.hpp"
#include "platform/sim/sim_drive_set.hpp"

namespace aca::commission {

// The simulated cell's six drives (the dynamics of aca sim's cell), at home at time 0;
// wait_until() runs them up to t at once.
class SimCommissionCell final : public CommissionCell {
 public:
  explicit SimCommissionCell(const Config& config);
  hal::CanPort& port() override { return drives_.port(); }
  TimeNs now() override { return now_; }
  void wait_until(TimeNs t) override;
  // The sim-only knobs (a drive set up otherwise than the config assumes): SimDrive's.
  sim::SimDrive& drive(int joint) { return drives_.drive(joint); }

 private:
  sim::SimDriveSet drives_;
  TimeNs now_ = 0;
};

// The config's SocketCAN interface, and with inputs.backend = "socketcan" the safety relay's
// message on its own socket; wait_until() sleeps on CLOCK_MONOTONIC, then reads the relay.
class SocketCanCommissionCell final : public CommissionCell {
 public:
  SocketCanCommissionCell() : port_(clock_), relay_port_(clock_) {}
  bool open(const Config& config, std::string& error);
  hal::CanPort& port() override { return port_; }
  TimeNs now() override { return clock_.now(); }
  void wait_until(TimeNs t) override;
  hal::DigitalInput* enabling() override { return relay_ ? &relay_->enabling() : nullptr; }
  hal::DigitalInput* estop() override { return relay_ ? &relay_->estop() : nullptr; }

 private:
  hal::MonotonicClock clock_;
  hal::SocketCanPort port_;
  hal::SocketCanPort relay_port_;
  std::optional<hal::CanRelayInputs> relay_;
};

}  // namespace aca::commission
