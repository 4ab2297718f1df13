// Every injectable fault is detected in the cycle whose receive() sees the evidence, with its
// kind, joint and time; quick stop reaches the drives on the same cycle's SYNC.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/platform/sim/drives/sim_rig.hpp"

namespace aca::test {
namespace {

using cia402::State;

class SimDrivesFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rig.boot());
    hold = rig.master.feedback().q_actual_rad;
  }
  // Runs cycles holding position until a fault is latched; returns the cycles it took.
  int cycles_until_fault(int max_cycles = 500) {
    for (int n = 1; n <= max_cycles; ++n) {
      rig.step(hold, true);
      if (rig.master.feedback().fault.kind != DriveFaultKind::kNone) return n;
    }
    return -1;
  }
  const DriveFault& fault() const { return rig.master.feedback().fault; }

  SimRig rig;
  JointVector hold;
};

TEST_F(SimDrivesFaults, DriveFaultDetectedInTheCycleItsEmcyArrives) {
  rig.drives.drive(2).inject_fault(0x2310);  // between two cycles
  EXPECT_EQ(cycles_until_fault(), 1);
  EXPECT_EQ(fault().kind, DriveFaultKind::kDriveFault);
  EXPECT_EQ(fault().joint, 2);
  EXPECT_EQ(fault().code, 0x2310u);
  EXPECT_EQ(fault().detected_at, rig.now);
  EXPECT_EQ(rig.master.feedback().joints[2].last_emcy_code, 0x2310);
  EXPECT_FALSE(rig.master.feedback().all_enabled);
}

TEST_F(SimDrivesFaults, FollowingErrorOfAJammedJoint) {
  rig.drives.drive(4).set_jammed(true);
  int fault_cycle = -1;
  int drive_fault_cycle = -1;
  for (int n = 1; n <= 200 && fault_cycle < 0; ++n) {
    JointVector target = hold;
    target[4] += 0.5 * n * to_seconds(kCycle);  // 0.5 rad/s ramp the jammed joint cannot follow
    rig.now += kCycle;
    rig.drives.advance(rig.now);
    // The drive's own detection (EMCY sent) happens inside advance(): evidence of this cycle.
    if (drive_fault_cycle < 0 && rig.drives.drive(4).state() != State::kOperationEnabled)
      drive_fault_cycle = n;
    rig.master.cycle(rig.now, target, true);
    if (fault().kind != DriveFaultKind::kNone) fault_cycle = n;
  }
  ASSERT_GT(drive_fault_cycle, 0);
  std::printf("following error: drive faulted in cycle %d, master detected in cycle %d\n",
              drive_fault_cycle, fault_cycle);
  EXPECT_EQ(fault_cycle, drive_fault_cycle);
  EXPECT_EQ(fault().kind, DriveFaultKind::kFollowingError);
  EXPECT_EQ(fault().joint, 4);
  EXPECT_EQ(fault().code, 0x8611u);
}

TEST_F(SimDrivesFaults, HeartbeatLossDetectedOneConsumerTimeoutAfterTheLastHeartbeat) {
  rig.drives.drive(5).set_heartbeat_lost(true);
  const TimeNs lost_at = rig.now;
  EXPECT_GT(cycles_until_fault(), 0);
  EXPECT_EQ(fault().kind, DriveFaultKind::kHeartbeatLost);
  EXPECT_EQ(fault().joint, 5);
  // The last heartbeat came at most one producer period before lost_at; detection is the first
  // cycle past the consumer timeout.
  const double after_s = to_seconds(fault().detected_at - lost_at);
  std::printf("heartbeat loss detected %.3f s after the producer stopped\n", after_s);
  EXPECT_LE(after_s, rig.config.heartbeat_timeout_s + to_seconds(kCycle));
  EXPECT_GE(after_s, rig.config.heartbeat_timeout_s - rig.config.bus.heartbeat_period_s);
}

TEST_F(SimDrivesFaults, BusOffDetectedInTheSameCycle) {
  rig.drives.bus().set_bus_off(true);
  EXPECT_EQ(cycles_until_fault(), 1);
  EXPECT_EQ(fault().kind, DriveFaultKind::kBusOff);
  EXPECT_EQ(fault().joint, -1);
  EXPECT_EQ(rig.master.feedback().bus_state, hal::BusState::kBusOff);
}

// STO opening on an enabled drive: its next TPDO says switch on disabled while the master still
// commands it enabled. That TPDO is the evidence (the transition timeout would be 50 cycles).
TEST_F(SimDrivesFaults, DriveThatDropsOutOfOperationEnabledIsLatchedOnItsNextTpdo) {
  rig.drives.drive(1).set_refuse_switch_on(true);  // between two cycles
  EXPECT_EQ(rig.drives.drive(1).state(), State::kSwitchOnDisabled);
  EXPECT_EQ(cycles_until_fault(), 2);  // the SYNC of cycle 1 samples it, cycle 2 reads it
  EXPECT_EQ(fault().kind, DriveFaultKind::kEnableLost);
  EXPECT_EQ(fault().joint, 1);
  EXPECT_STREQ(drive_fault_name(fault().kind), "enable_lost");
}

// The orderly end takes drives out of operation enabled on purpose: no fault.
TEST_F(SimDrivesFaults, DisablingOnPurposeIsNoEnableLost) {
  for (int n = 0; n < 50; ++n) rig.step(hold, false);
  EXPECT_EQ(fault().kind, DriveFaultKind::kNone);
  EXPECT_NE(rig.drives.drive(0).state(), State::kOperationEnabled);
}

TEST_F(SimDrivesFaults, FullTxQueueIsABusFault) {
  rig.drives.bus().refuse_sends(1);
  // The refused frame is seen through the port's counter in the next receive().
  EXPECT_EQ(cycles_until_fault(), 2);
  EXPECT_EQ(fault().kind, DriveFaultKind::kTxQueueFull);
  EXPECT_EQ(rig.master.feedback().counters.tx_refused, 1u);
}

TEST_F(SimDrivesFaults, LostTpdosAreCountedWithoutFault) {
  rig.drives.bus().drop_frames(3, 0x182);
  for (int n = 0; n < 20; ++n) rig.step(hold, true);
  EXPECT_EQ(fault().kind, DriveFaultKind::kNone);
  EXPECT_EQ(rig.master.feedback().counters.tpdo_missed, 3u);
  EXPECT_TRUE(rig.master.feedback().all_enabled);
}

TEST_F(SimDrivesFaults, DriveThatStopsSendingPdosIsAFault) {
  rig.drives.bus().drop_frames(1000000, 0x183);  // heartbeats still come, TPDOs never
  const TimeNs from = rig.now;
  EXPECT_GT(cycles_until_fault(), 0);
  EXPECT_EQ(fault().kind, DriveFaultKind::kPdoTimeout);
  EXPECT_EQ(fault().joint, 2);
  // The TPDO already queued arrives one cycle after `from`; the timeout runs from there and is
  // seen in the first cycle past it.
  const double after_s = to_seconds(fault().detected_at - from);
  EXPECT_GT(after_s, rig.config.heartbeat_timeout_s);
  EXPECT_LE(after_s, rig.config.heartbeat_timeout_s + 2 * to_seconds(kCycle) + 1e-9);
}

TEST_F(SimDrivesFaults, AllFramesLostEndsAsHeartbeatLoss) {
  rig.drives.bus().drop_frames(1000000);
  EXPECT_GT(cycles_until_fault(), 0);
  EXPECT_EQ(fault().kind, DriveFaultKind::kHeartbeatLost);
}

TEST_F(SimDrivesFaults, QuickStopReachesEveryDriveOnTheSameCyclesSync) {
  rig.now += kCycle;
  rig.drives.advance(rig.now);
  rig.master.receive(rig.now);
  rig.master.quick_stop_all();  // the supervisor's reaction inside the cycle
  rig.master.transmit(rig.now, hold, true);
  for (int j = 0; j < kArmJoints; ++j)
    EXPECT_EQ(rig.drives.drive(j).state(), State::kQuickStopActive) << j;
  for (int n = 0; n < 10; ++n) rig.step(hold, true);  // enable alone does not undo it
  for (int j = 0; j < kArmJoints; ++j)
    EXPECT_EQ(rig.drives.drive(j).state(), State::kQuickStopActive) << j;
  EXPECT_TRUE(rig.master.feedback().quick_stop);
}

// A quick stop brakes at each drive's configured deceleration (0x6085), the value the
// separation guard's T_s assumes, not at what the power stage could do.
TEST_F(SimDrivesFaults, QuickStopBrakesAtTheConfiguredDeceleration) {
  JointVector target = hold;
  for (int n = 0; n < 150; ++n) {  // every joint up to 1 rad/s
    target += JointVector::Constant(1.0 * to_seconds(kCycle));
    rig.step(target, true);
  }
  rig.now += kCycle;
  rig.drives.advance(rig.now);
  JointVector v0;
  for (int j = 0; j < kArmJoints; ++j) v0(j) = rig.drives.drive(j).velocity_rad_s();
  ASSERT_GT(v0.cwiseAbs().minCoeff(), 0.9);
  rig.master.receive(rig.now);
  rig.master.quick_stop_all();
  rig.master.transmit(rig.now, target, true);
  const TimeNs stop_at = rig.now;
  rig.now += kCycle;
  rig.drives.advance(rig.now);
  for (int j = 0; j < kArmJoints; ++j) {
    ASSERT_EQ(rig.drives.drive(j).state(), State::kQuickStopActive) << j;
    const double decel = rig.config.joints[static_cast<std::size_t>(j)].quick_stop_decel_radps2;
    const double dv = std::abs(v0(j)) - std::abs(rig.drives.drive(j).velocity_rad_s());
    EXPECT_NEAR(dv, decel * to_seconds(rig.now - stop_at), 1e-6) << j;
  }
}

TEST_F(SimDrivesFaults, FaultResetIsTheExplicitRecovery) {
  rig.drives.drive(1).inject_fault(0x3210);
  cycles_until_fault();
  rig.master.quick_stop_all();
  for (int n = 0; n < 50; ++n) rig.step(hold, true);
  EXPECT_EQ(rig.drives.drive(1).state(), State::kFault);  // never left by itself
  rig.master.fault_reset();
  const TimeNs reset_at = rig.now;
  int n = 0;
  while (!rig.master.feedback().all_enabled && n++ < 100) {
    rig.step(rig.master.feedback().q_actual_rad, true);
  }
  EXPECT_TRUE(rig.master.feedback().all_enabled);
  EXPECT_EQ(fault().kind, DriveFaultKind::kNone);
  std::printf("fault reset -> all enabled again in %.3f s\n", to_seconds(rig.now - reset_at));
}

TEST(SimDrivesFaultsAtBoot, DriveThatNeverLeavesSwitchOnDisabled) {
  SimRig rig;
  rig.drives.drive(3).set_refuse_switch_on(true);
  EXPECT_FALSE(rig.boot(1.0));
  const DriveFault& f = rig.master.feedback().fault;
  EXPECT_EQ(f.kind, DriveFaultKind::kTransitionTimeout);
  EXPECT_EQ(f.joint, 3);
  EXPECT_EQ(rig.master.feedback().joints[3].state, State::kSwitchOnDisabled);
  std::printf("switch-on refusal reported at %.3f s (transition timeout %.3f s)\n",
              to_seconds(f.detected_at), rig.config.transition_timeout_s);
}

}  // namespace
}  // namespace aca::test
