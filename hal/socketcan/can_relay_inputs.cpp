#include "hal/socketcan/can_relay_inputs.hpp"

namespace aca::hal {

CanRelayInputs::CanRelayInputs(CanPort& port, std::uint32_t id, int enabling_bit, int estop_bit)
    : port_(port), id_(id), enabling_(*this, enabling_bit), estop_(*this, estop_bit) {}

void CanRelayInputs::poll() {
  CanRxFrame rx;
  for (int i = 0; i < kMaxFramesPerPoll && port_.receive(rx) == 1; ++i) {
    const CanFrame& f = rx.frame;
    if (f.id != id_ || f.extended || f.rtr || f.dlc < 1) continue;
    valid_ = true;
    bits_ = f.data[0];
    time_ns_ = rx.rx_time;
  }
}

// Both inputs read the same frame: polling once per read keeps each reading current.
DigitalReading CanRelayInputs::Bit::read() {
  relay_.poll();
  return {relay_.valid_, ((relay_.bits_ >> bit_) & 1u) != 0, relay_.time_ns_};
}

}  // namespace aca::hal
