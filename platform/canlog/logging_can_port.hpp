#pragma once
// A CanPort that forwards to another and pushes every frame sent or received into the bus log's
// ring (allocation-free): the one place both the sim and the box tap the bus.
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "platform/canlog/can_log_ring.hpp"

namespace aca::canlog {

class LoggingCanPort final : public hal::CanPort {
 public:
  // clock stamps sent frames; received ones keep their rx_time.
  LoggingCanPort(hal::CanPort& inner, const hal::Clock& clock, CanLogRing& ring)
      : inner_(inner), clock_(clock), ring_(ring) {}

  int send(const hal::CanFrame& frame) override {
    const int r = inner_.send(frame);
    if (r == 1) ring_.push({clock_.now(), frame, true});
    return r;
  }
  int receive(hal::CanRxFrame& out) override {
    const int r = inner_.receive(out);
    if (r == 1) ring_.push({out.rx_time, out.frame, false});
    return r;
  }
  hal::CanBusStatus status() const override { return inner_.status(); }

 private:
  hal::CanPort& inner_;
  const hal::Clock& clock_;
  CanLogRing& ring_;
};

}  // namespace aca::canlog
