#pragma once
// A SocketCanPort on one end of a socketpair (this kernel has no AF_CAN) and the test, as the
// bus, on the other: the fixture the socketcan suites share.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/posix/monotonic_clock.hpp"
#include "hal/socketcan/socketcan_port.hpp"

namespace aca::test {

class SocketPairPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_DGRAM, 0, fds), 0) << std::strerror(errno);
    port.adopt(fds[0]);
    peer = fds[1];
  }
  void TearDown() override { ::close(peer); }
  // The bus delivers f to the port.
  void peer_send(const can_frame& f) {
    ASSERT_EQ(::send(peer, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
  }

  hal::MonotonicClock clock;
  hal::SocketCanPort port{clock};
  int peer = -1;
};

}  // namespace aca::test
