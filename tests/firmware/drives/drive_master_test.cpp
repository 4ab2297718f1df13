// The master against a scripted port: what it sends, in which order, and how it reads replies.
#include <gtest/gtest.h>

#include <array>

#include "firmware/drives/drive_master.hpp"
#include "tests/firmware/drives/frame_expect.hpp"

namespace aca::test {
namespace {

class ScriptedPort : public hal::CanPort {
 public:
  int send(const hal::CanFrame& f) override {
    if (sent_count < static_cast<int>(sent.size()))
      sent[static_cast<std::size_t>(sent_count++)] = f;
    return 1;
  }
  int receive(hal::CanRxFrame& out) override {
    if (next >= queued) return 0;
    out = {rx[static_cast<std::size_t>(next++)], 0};
    return 1;
  }
  hal::CanBusStatus status() const override { return {}; }
  void queue(const hal::CanFrame& f) { rx[static_cast<std::size_t>(queued++)] = f; }
  void clear_sent() { sent_count = 0; }

  std::array<hal::CanFrame, 64> sent{};
  int sent_count = 0;
  std::array<hal::CanFrame, 64> rx{};
  int queued = 0;
  int next = 0;
};

TEST(DriveMaster, BootStartsWithResetCommunicationThenSdoAfterBootUp) {
  ScriptedPort port;
  DriveConfig config;
  DriveMaster master(config, port);
  const JointVector q = JointVector::Zero();
  master.cycle(4 * kNsPerMs, q, true);
  ASSERT_EQ(port.sent_count, 3);
  EXPECT_TRUE(frame_is(port.sent[0], 0x77F, {0x05}));        // the master's heartbeat, node 127
  EXPECT_TRUE(frame_is(port.sent[1], 0x000, {0x82, 0x00}));  // reset communication, all nodes
  EXPECT_TRUE(frame_is(port.sent[2], 0x080, {}));            // SYNC every cycle
  port.clear_sent();
  port.queue(frame(0x703, {0x00}));  // boot-up of node 3
  master.cycle(8 * kNsPerMs, q, true);
  ASSERT_EQ(port.sent_count, 2);
  EXPECT_TRUE(frame_is(port.sent[0], 0x603, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(master.feedback().joints[2].phase, DrivePhase::kConfiguring);
  port.clear_sent();
  // A drive that is not a CiA 402 device (device type 401) fails its boot.
  port.queue(frame(0x583, {0x43, 0x00, 0x10, 0x00, 0x91, 0x01, 0x00, 0x00}));
  master.cycle(12 * kNsPerMs, q, true);
  EXPECT_EQ(master.feedback().fault.kind, DriveFaultKind::kBootFailed);
  EXPECT_EQ(master.feedback().fault.joint, 2);
  EXPECT_EQ(master.feedback().fault.code, 0x0191u);
  EXPECT_EQ(master.feedback().joints[2].phase, DrivePhase::kFailed);
}

TEST(DriveMaster, SdoAbortIsReportedWithItsCode) {
  ScriptedPort port;
  DriveMaster master(DriveConfig{}, port);
  const JointVector q = JointVector::Zero();
  master.cycle(4 * kNsPerMs, q, true);
  port.queue(frame(0x701, {0x00}));
  master.cycle(8 * kNsPerMs, q, true);
  port.queue(frame(0x581, {0x80, 0x00, 0x10, 0x00, 0x00, 0x00, 0x02, 0x06}));
  master.cycle(12 * kNsPerMs, q, true);
  EXPECT_EQ(master.feedback().fault.kind, DriveFaultKind::kBootFailed);
  EXPECT_EQ(master.feedback().fault.code, 0x06020000u);
  EXPECT_STREQ(drive_fault_name(master.feedback().fault.kind), "boot_failed");
}

TEST(DriveMaster, NoBootUpIsABootTimeout) {
  ScriptedPort port;
  DriveConfig config;
  config.boot_timeout_s = 0.1;
  DriveMaster master(config, port);
  TimeNs t = 0;
  while (master.feedback().fault.kind == DriveFaultKind::kNone && t < kNsPerS) {
    t += 4 * kNsPerMs;
    master.cycle(t, JointVector::Zero(), true);
  }
  EXPECT_EQ(master.feedback().fault.kind, DriveFaultKind::kBootTimeout);
  EXPECT_NEAR(to_seconds(master.feedback().fault.detected_at), 0.1 + 0.004, 0.0041);
}

}  // namespace
}  // namespace aca::test
