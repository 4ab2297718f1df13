#pragma once
// A CAN port with nothing on the bus: sends succeed, nothing is ever received. Serves the loop
// until the simulated drives are wired in, and dry runs without drives.
#include "hal/can_port.hpp"

namespace aca::sim {

class NullCanPort final : public hal::CanPort {
 public:
  int send(const hal::CanFrame&) override {
    ++sent_;
    return 1;
  }
  int receive(hal::CanRxFrame&) override { return 0; }
  hal::CanBusStatus status() const override { return {}; }
  std::uint64_t sent() const { return sent_; }

 private:
  std::uint64_t sent_ = 0;
};

}  // namespace aca::sim
