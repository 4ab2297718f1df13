// The SocketCAN backend over a socketpair(AF_UNIX, SOCK_DGRAM) carrying struct can_frame
// datagrams: the same framing, error-frame, timestamp and tx-full code as on a CAN interface.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "firmware/drives/drive_master.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "hal/socketcan/can_frame_codec.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "tests/hal/socketcan/socket_pair_port.hpp"

namespace aca::test {
namespace {

using hal::socketcan::apply_error_frame;

can_frame linux_frame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

using SocketPairPort = test::SocketPairPortTest;

TEST(SocketCanCodec, DataFramesBothWays) {
  hal::CanFrame f;
  f.id = 0x603;
  f.dlc = 8;
  f.data = {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0};
  const can_frame l = hal::socketcan::to_linux(f);
  EXPECT_EQ(l.can_id, 0x603u);
  EXPECT_EQ(l.len, 8);
  EXPECT_EQ(std::memcmp(l.data, f.data.data(), 8), 0);
  f.extended = true;
  f.id = 0x1ABCDEF;
  EXPECT_EQ(hal::socketcan::to_linux(f).can_id, 0x1ABCDEFu | CAN_EFF_FLAG);
  hal::CanFrame back;
  ASSERT_TRUE(hal::socketcan::from_linux(linux_frame(0x181 | CAN_RTR_FLAG, {}), back));
  EXPECT_EQ(back.id, 0x181u);
  EXPECT_TRUE(back.rtr);
  EXPECT_FALSE(back.extended);
  can_frame bad = linux_frame(0x181, {});
  bad.len = 9;
  EXPECT_FALSE(hal::socketcan::from_linux(bad, back));
}

TEST(SocketCanCodec, FiltersAreExactlyTheMastersIds) {
  const std::array<std::uint8_t, 6> nodes{1, 2, 3, 4, 5, 6};
  const auto filters = hal::socketcan::master_filters(nodes);
  ASSERT_EQ(filters.size(), 24u);
  EXPECT_EQ(filters[0].can_id, 0x081u);
  EXPECT_EQ(filters[1].can_id, 0x181u);
  EXPECT_EQ(filters[2].can_id, 0x581u);
  EXPECT_EQ(filters[3].can_id, 0x701u);
  EXPECT_EQ(filters[23].can_id, 0x706u);
  for (const can_filter& f : filters)
    EXPECT_EQ(f.can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
}

TEST(SocketCanCodec, ErrorFramesToBusState) {
  hal::CanBusStatus s;
  apply_error_frame(
      linux_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 0, 0}), s);
  EXPECT_EQ(s.state, hal::BusState::kErrorPassive);
  apply_error_frame(
      linux_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE, 0, 0, 0, 0, 0, 0}), s);
  EXPECT_EQ(s.state, hal::BusState::kErrorActive);
  apply_error_frame(
      linux_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_OVERFLOW, 0, 0, 0, 0, 0, 0}), s);
  EXPECT_EQ(s.rx_overrun_count, 1u);
  apply_error_frame(linux_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}), s);
  EXPECT_EQ(s.state, hal::BusState::kBusOff);
  apply_error_frame(linux_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0}), s);
  EXPECT_EQ(s.state, hal::BusState::kErrorActive);
  EXPECT_EQ(s.restart_count, 1u);
  EXPECT_EQ(s.error_frame_count, 5u);
}

TEST(SocketCanCodec, SendErrnoClassification) {
  EXPECT_EQ(hal::socketcan::classify_send_errno(ENOBUFS), 0);
  EXPECT_EQ(hal::socketcan::classify_send_errno(EAGAIN), 0);
  EXPECT_EQ(hal::socketcan::classify_send_errno(ENETDOWN), -1);
  EXPECT_EQ(hal::socketcan::classify_send_errno(EBADF), -1);
}

TEST_F(SocketPairPort, SendWritesOneCanFrameDatagram) {
  hal::CanFrame f;
  f.id = 0x201;
  f.dlc = 6;
  f.data = {0x0F, 0x00, 0xE8, 0x03, 0x00, 0x00, 0, 0};
  ASSERT_EQ(port.send(f), 1);
  can_frame got;
  ASSERT_EQ(::recv(peer, &got, sizeof got, 0), static_cast<ssize_t>(sizeof got));
  EXPECT_EQ(got.can_id, 0x201u);
  EXPECT_EQ(got.len, 6);
  const std::uint8_t expect[6] = {0x0F, 0x00, 0xE8, 0x03, 0x00, 0x00};
  EXPECT_EQ(std::memcmp(got.data, expect, 6), 0);
}

TEST_F(SocketPairPort, ReceiveWithKernelTimestampOnTheMonotonicClock) {
  hal::CanRxFrame rx;
  EXPECT_EQ(port.receive(rx), 0);  // nothing waiting: does not block
  const TimeNs before = clock.now();
  peer_send(linux_frame(0x183, {0x37, 0x02, 0x10, 0x00, 0x00, 0x00}));
  usleep(2000);
  ASSERT_EQ(port.receive(rx), 1);
  const TimeNs after = clock.now();
  EXPECT_EQ(rx.frame.id, 0x183u);
  EXPECT_EQ(rx.frame.dlc, 6);
  EXPECT_EQ(rx.frame.data[2], 0x10);
  if (port.kernel_timestamps() == 0) {
    GTEST_SKIP() << "this socket family gives no SO_TIMESTAMP: rx_time is the receive call's";
  }
  // The kernel stamped it when it was queued: before the 2 ms sleep ended.
  EXPECT_GE(rx.rx_time, before - 100 * kNsPerUs);
  EXPECT_LT(rx.rx_time, after - kNsPerMs);
}

TEST_F(SocketPairPort, ErrorFramesAndShortDatagramsAreConsumedNotReturned) {
  peer_send(linux_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  const char junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::send(peer, junk, sizeof junk, 0), 5);
  peer_send(linux_frame(0x701, {0x05}));
  hal::CanRxFrame rx;
  ASSERT_EQ(port.receive(rx), 1);
  EXPECT_EQ(rx.frame.id, 0x701u);
  EXPECT_EQ(port.status().state, hal::BusState::kBusOff);
  EXPECT_EQ(port.status().error_frame_count, 1u);
  EXPECT_EQ(port.short_datagrams(), 1u);
  EXPECT_EQ(port.receive(rx), 0);
}

TEST_F(SocketPairPort, FullTxQueueIsCountedAndNeverSpunOn) {
  const int small = 4096;
  setsockopt(port.fd(), SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
  hal::CanFrame f;
  f.id = 0x080;
  int sent = 0;
  int refused = 0;
  for (int i = 0; i < 100000 && refused < 3; ++i) {
    const int r = port.send(f);  // the peer never reads: the queue fills up
    ASSERT_GE(r, 0);
    (r == 1 ? sent : refused)++;
  }
  EXPECT_GT(sent, 0);
  EXPECT_EQ(refused, 3);
  EXPECT_EQ(port.status().tx_queue_full_count, 3u);
}

TEST_F(SocketPairPort, DriveMasterRaisesTheFullQueueAsABusFault) {
  const int small = 4096;
  setsockopt(port.fd(), SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
  DriveMaster master(DriveConfig{}, port);
  TimeNs t = 0;
  for (int n = 0; n < 100000 && master.feedback().fault.kind == DriveFaultKind::kNone; ++n) {
    t += 4 * kNsPerMs;
    master.cycle(t, JointVector::Zero(), true);
  }
  EXPECT_EQ(master.feedback().fault.kind, DriveFaultKind::kTxQueueFull);
  EXPECT_EQ(master.feedback().fault.joint, -1);
  // The first datagrams on the wire: the master's heartbeat (node 127, operational), then NMT
  // reset communication to every node.
  can_frame first;
  ASSERT_EQ(::recv(peer, &first, sizeof first, 0), static_cast<ssize_t>(sizeof first));
  EXPECT_EQ(first.can_id, 0x77Fu);
  EXPECT_EQ(first.len, 1);
  EXPECT_EQ(first.data[0], 0x05);
  can_frame second;
  ASSERT_EQ(::recv(peer, &second, sizeof second, 0), static_cast<ssize_t>(sizeof second));
  EXPECT_EQ(second.can_id, 0x000u);
  EXPECT_EQ(second.len, 2);
  EXPECT_EQ(second.data[0], 0x82);
}

TEST_F(SocketPairPort, ClosedPortIsAnError) {
  port.close();
  hal::CanRxFrame rx;
  EXPECT_EQ(port.send(hal::CanFrame{}), -1);
  EXPECT_EQ(port.receive(rx), -1);
}

TEST(SocketCanInterface, OpenRealInterface) {
  hal::MonotonicClock clock;
  hal::SocketCanPort port(clock);
  char error[160];
  if (!port.open("can0", {1, 2, 3, 4, 5, 6}, error, sizeof error)) {
    GTEST_SKIP() << "needs a real CAN interface can0 (this kernel has no AF_CAN/vcan): " << error;
  }
  hal::CanFrame sync;
  sync.id = 0x080;
  EXPECT_GE(port.send(sync), 0);
  EXPECT_NE(port.status().state, hal::BusState::kBusOff);
}

}  // namespace
}  // namespace aca::test
