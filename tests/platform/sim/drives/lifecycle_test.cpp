// The drives' side of the lifecycle (issue 17): the master's heartbeat watched by every drive's
// consumer (0x1016) with a quick stop when it is missed (0x6007), the quick stop option
// (0x605A) and the identity (0x1018) set and checked at boot, and the orderly shutdown.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/platform/sim/drives/sim_rig.hpp"

namespace aca::test {
namespace {

using cia402::State;

// A moving target for every joint: 0.5 rad/s from where the arm stands.
JointVector moving_target(const JointVector& q0, int cycles) {
  return q0 + JointVector::Constant(0.5 * to_seconds(cycles * kCycle));
}

// The master dies mid-motion (its process killed: it sends nothing more) while the cell runs
// on: every drive misses the master's heartbeat within its consumer time and quick-stops on
// its own, braking to standstill.
TEST(SimDrivesLifecycle, DrivesQuickStopWhenTheMastersHeartbeatStops) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector q0 = rig.master.feedback().q_actual_rad;
  for (int n = 1; n <= 100; ++n) rig.step(moving_target(q0, n), true);
  for (int j = 0; j < kArmJoints; ++j) {
    ASSERT_EQ(rig.drives.drive(j).state(), State::kOperationEnabled);
    ASSERT_GT(std::abs(rig.drives.drive(j).velocity_rad_s()), 0.3);
  }
  const TimeNs died = rig.now;
  const TimeNs consumer = from_seconds(rig.config.bus.master_heartbeat_timeout_s);
  // Up to just before the consumer time (less one heartbeat period): nothing happens.
  rig.drives.advance(died + consumer - from_seconds(rig.config.bus.master_heartbeat_period_s));
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).state(), State::kOperationEnabled) << j;
  }
  rig.drives.advance(died + consumer + kCycle);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_TRUE(rig.drives.drive(j).master_heartbeat_missed()) << j;
    EXPECT_EQ(rig.drives.drive(j).state(), State::kQuickStopActive) << j;
  }
  rig.drives.advance(died + consumer + from_seconds(0.5));  // 0.5 rad/s at >= 10 rad/s^2
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).velocity_rad_s(), 0.0) << j;
    // 0x605A = 6 (the default): the drive holds in quick stop active.
    EXPECT_EQ(rig.drives.drive(j).state(), State::kQuickStopActive) << j;
  }
}

// A master that keeps running keeps the drives enabled: its heartbeat is what they watch.
TEST(SimDrivesLifecycle, ALiveMasterKeepsTheDrivesEnabled) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector hold = rig.master.feedback().q_actual_rad;
  for (int n = 0; n < 500; ++n) rig.step(hold, true);  // 2 s, eight consumer times
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_FALSE(rig.drives.drive(j).master_heartbeat_missed()) << j;
    EXPECT_EQ(rig.drives.drive(j).state(), State::kOperationEnabled) << j;
  }
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
}

// 0x605A from the config: 2 (quick stop ramp, then switch on disabled).
TEST(SimDrivesLifecycle, QuickStopOptionFromTheConfigIsWhatTheDrivesDo) {
  DriveConfig config = rig_config();
  config.quick_stop_option = 2;
  SimRig rig(config);
  ASSERT_TRUE(rig.boot());
  const JointVector q0 = rig.master.feedback().q_actual_rad;
  for (int n = 1; n <= 50; ++n) rig.step(moving_target(q0, n), true);
  rig.master.quick_stop_all();
  for (int n = 0; n < 100; ++n) rig.step(rig.master.feedback().q_actual_rad, true);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).state(), State::kSwitchOnDisabled) << j;
    EXPECT_EQ(rig.drives.drive(j).velocity_rad_s(), 0.0) << j;
  }
}

// A drive that reports another vendor or product is refused at boot, with a fault that says so,
// and never enabled.
TEST(SimDrivesLifecycle, WrongIdentityIsAFaultAndTheDriveIsNeverEnabled) {
  for (const bool wrong_vendor : {true, false}) {
    SimRig rig;
    const DriveIdentity id = rig.config.identity;
    rig.drives.drive(4).set_identity(wrong_vendor ? 0x1234 : id.vendor_id,
                                     wrong_vendor ? id.product_code : 0x9999);
    EXPECT_FALSE(rig.boot(1.0));
    const DriveFault& fault = rig.master.feedback().fault;
    EXPECT_EQ(fault.kind, DriveFaultKind::kIdentityMismatch);
    EXPECT_STREQ(drive_fault_name(fault.kind), "identity_mismatch");
    EXPECT_EQ(fault.joint, 4);
    EXPECT_EQ(fault.code, wrong_vendor ? 0x1234u : 0x9999u);
    EXPECT_EQ(rig.master.feedback().joints[4].phase, DrivePhase::kFailed);
    EXPECT_NE(rig.drives.drive(4).state(), State::kOperationEnabled);
    EXPECT_FALSE(rig.master.feedback().all_enabled);
  }
}

// The device name (0x1008, 27 bytes) is read at boot by a segmented upload, end to end.
TEST(SimDrivesLifecycle, DeviceNameIsReadInSegmentsAtBoot) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_STREQ(rig.master.feedback().joints[static_cast<std::size_t>(j)].device_name.data(),
                 "ACA simulated CiA 402 servo")
        << j;
  }
  EXPECT_EQ(rig.master.feedback().counters.rx_malformed, 0u);
}

// Without enable the drives stay in switch on disabled: no voltage on a motor (a dry run).
TEST(SimDrivesLifecycle, WithoutEnableNoDriveIsEverSwitchedOn) {
  SimRig rig;
  for (int n = 0; n < 250; ++n) rig.step(JointVector::Zero(), false);
  EXPECT_TRUE(rig.master.feedback().booted);
  EXPECT_FALSE(rig.master.feedback().ever_enabled);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).state(), State::kSwitchOnDisabled) << j;
  }
}

// The orderly end: shutdown (-> ready to switch on), disable voltage (-> switch on disabled),
// NMT pre-operational, each step once the statuswords show the last; no fault on the way.
TEST(SimDrivesLifecycle, ShutdownDisablesTheDrivesThenPutsThemPreOperational) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  EXPECT_TRUE(rig.master.feedback().ever_enabled);
  const JointVector hold = rig.master.feedback().q_actual_rad;
  rig.step(hold, true);
  rig.master.shut_down();
  bool saw_ready = false;
  int n = 0;
  for (; n < 50 && !rig.master.feedback().shut_down; ++n) {
    rig.step(hold, true);
    saw_ready = saw_ready || rig.drives.drive(0).state() == State::kReadyToSwitchOn;
  }
  EXPECT_TRUE(rig.master.feedback().shut_down);
  EXPECT_LE(n, 5);  // two transitions and the NMT command, a cycle each
  EXPECT_TRUE(saw_ready);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).state(), State::kSwitchOnDisabled) << j;
    EXPECT_TRUE(rig.drives.drive(j).pre_operational()) << j;
  }
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
  // After it the master only keeps its heartbeat going: no timeout of its own is latched.
  for (int k = 0; k < 200; ++k) rig.step(hold, true);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_FALSE(rig.drives.drive(j).master_heartbeat_missed()) << j;
  }
}

// A drive that ignores the shutdown does not keep the master waiting: the step's timeout is
// latched for it, and the sequence goes on.
TEST(SimDrivesLifecycle, ADriveThatIgnoresTheShutdownIsLatchedAndTheSequenceEnds) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector hold = rig.master.feedback().q_actual_rad;
  rig.master.shut_down();
  // Its TPDOs lost: the master never sees its statusword leave operation enabled.
  rig.drives.bus().drop_frames(1000, 0x180 + rig.config.bus.node_ids[3]);
  int n = 0;
  for (; n < 200 && !rig.master.feedback().shut_down; ++n) rig.step(hold, true);
  EXPECT_TRUE(rig.master.feedback().shut_down);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kTransitionTimeout);
  EXPECT_EQ(rig.master.feedback().fault.joint, 3);
  EXPECT_LE(to_seconds(n * kCycle), 2 * rig.config.transition_timeout_s + 0.05);
}

// Bus-off: latched; a fault reset before the kernel restarted the controller is refused (the
// fault stays); the restart alone re-boots nothing; the reset after it boots every drive again.
TEST(SimDrivesLifecycle, BusOffWaitsForTheRestartThenRebootsOnlyOnAFaultReset) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector hold = rig.master.feedback().q_actual_rad;
  // CiA 301: a consumer starts at the first heartbeat it sees after it was configured.
  for (int n = 0; n < 25; ++n) rig.step(hold, true);
  rig.drives.bus().set_bus_off(true);
  for (int n = 0; n < 100; ++n) rig.step(hold, true);  // 0.4 s: the drives lose the master
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kBusOff);
  EXPECT_TRUE(rig.master.feedback().bus_off_latched);
  EXPECT_FALSE(rig.master.fault_reset());  // still bus-off
  rig.step(hold, true);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kBusOff);
  rig.drives.bus().set_bus_off(false);  // the kernel's restart (restart-ms)
  for (int n = 0; n < 250; ++n) rig.step(hold, true);
  EXPECT_TRUE(rig.master.feedback().bus_restarted);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kBusOff);  // still latched
  EXPECT_FALSE(rig.master.feedback().all_enabled);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_TRUE(rig.drives.drive(j).master_heartbeat_missed()) << j;
    EXPECT_NE(rig.drives.drive(j).state(), State::kOperationEnabled) << j;
  }
  ASSERT_TRUE(rig.master.fault_reset());
  EXPECT_FALSE(rig.master.feedback().bus_off_latched);
  const double reset_at = to_seconds(rig.now);
  EXPECT_TRUE(rig.boot(reset_at + 2.0));  // reset communication, the whole boot plan again
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
}

}  // namespace
}  // namespace aca::test
