#pragma once
// The enabling and e-stop inputs from a safety relay's status message on CAN: one standard id,
// byte 0 one bit per input (1 = enabling held / e-stop released). Every frame with the id
// confirms both inputs at its receive time; a frame too short to carry byte 0 is ignored (the
// loop then sees the inputs age, and lost after the timeout). Reads through any hal::CanPort (a
// SocketCanPort opened for the id on the box; a socketpair in the tests).
#include <cstdint>

#include "hal/can_port.hpp"
#include "hal/digital_input.hpp"

namespace aca::hal {

class CanRelayInputs {
 public:
  CanRelayInputs(CanPort& port, std::uint32_t id, int enabling_bit, int estop_bit);

  DigitalInput& enabling() { return enabling_; }
  DigitalInput& estop() { return estop_; }
  // Drains the port (bounded); both inputs' readings follow the newest frame.
  void poll();

 private:
  class Bit final : public DigitalInput {
   public:
    Bit(CanRelayInputs& relay, int bit) : relay_(relay), bit_(bit) {}
    DigitalReading read() override;

   private:
    CanRelayInputs& relay_;
    int bit_;
  };
  static constexpr int kMaxFramesPerPoll = 64;

  CanPort& port_;
  std::uint32_t id_;
  bool valid_ = false;
  std::uint8_t bits_ = 0;
  TimeNs time_ns_ = -1;
  Bit enabling_;
  Bit estop_;
};

}  // namespace aca::hal
