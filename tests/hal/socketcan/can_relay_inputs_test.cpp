// The safety relay's CAN message into the enabling and e-stop inputs, over the SocketCAN port on
// a socketpair (this kernel has no AF_CAN): bits decoded, other ids and short frames ignored,
// and the readings' time the frame's, so a silent relay ages into a lost input.
#include "hal/socketcan/can_relay_inputs.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/posix/monotonic_clock.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "tests/hal/socketcan/socket_pair_port.hpp"

namespace aca {
namespace {

constexpr std::uint32_t kRelayId = 0x1A0;

class RelayOverSocketPair : public test::SocketPairPortTest {
 protected:
  void send(std::uint32_t id, std::uint8_t len, std::uint8_t byte0) {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    f.data[0] = byte0;
    peer_send(f);
  }

  hal::CanRelayInputs relay{port, kRelayId, 0, 1};
};

TEST_F(RelayOverSocketPair, NothingReceivedIsNotValid) {
  EXPECT_FALSE(relay.enabling().read().valid);
  EXPECT_FALSE(relay.estop().read().valid);
}

TEST_F(RelayOverSocketPair, BitsOfByteZeroAreTheInputs) {
  const TimeNs before = clock.now();
  send(kRelayId, 1, 0b11);  // enabling held, e-stop released
  hal::DigitalReading e = relay.enabling().read(), s = relay.estop().read();
  EXPECT_TRUE(e.valid && e.active);
  EXPECT_TRUE(s.valid && s.active);
  EXPECT_GE(e.time_ns, before);
  EXPECT_LE(e.time_ns, clock.now());
  send(kRelayId, 8, 0b01);  // e-stop pressed
  EXPECT_TRUE(relay.enabling().read().active);
  EXPECT_FALSE(relay.estop().read().active);
  send(kRelayId, 1, 0b10);  // enabling released
  EXPECT_FALSE(relay.enabling().read().active);
  EXPECT_TRUE(relay.estop().read().active);
}

TEST_F(RelayOverSocketPair, OtherIdsAndEmptyFramesDoNotConfirm) {
  send(kRelayId, 1, 0b11);
  const TimeNs confirmed = relay.estop().read().time_ns;
  send(kRelayId + 1, 1, 0b00);             // another node's frame
  send(kRelayId, 0, 0b00);                 // too short to carry byte 0
  send(kRelayId | CAN_EFF_FLAG, 1, 0b00);  // an extended id is another message
  const hal::DigitalReading s = relay.estop().read();
  EXPECT_TRUE(s.active);
  EXPECT_EQ(s.time_ns, confirmed);  // it ages: lost after the loop's timeout
}

}  // namespace
}  // namespace aca
