// Feedback no drive can produce latches implausible_feedback (issue 18), and honest motion never
// does: the limits come from the arm's joint limits (config::set_feedback_plausibility).
#include <gtest/gtest.h>

#include "platform/config/drive_config_reader.hpp"
#include "platform/sim/virtual_clock.hpp"
#include "tests/platform/sim/drives/sim_rig.hpp"

namespace aca::test {
namespace {

DriveConfig plausible_config() {
  DriveConfig c = rig_config();
  config::set_feedback_plausibility(JointLimits{}, c);
  return c;
}

struct PlausibleRig : SimRig {
  PlausibleRig() : SimRig(plausible_config()) {}
  // A forged TPDO of drive `joint` (node joint + 1), arriving with this cycle's frames.
  void forge(int joint, std::uint16_t statusword, std::int32_t counts) {
    hal::CanFrame f;
    f.id = 0x181 + static_cast<std::uint32_t>(joint);
    f.dlc = 6;
    f.data[0] = static_cast<std::uint8_t>(statusword);
    f.data[1] = static_cast<std::uint8_t>(statusword >> 8);
    for (int b = 0; b < 4; ++b)
      f.data[2 + b] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(counts) >> (8 * b));
    drives.bus().node_send(f);
  }
};

TEST(SimDrivesPlausibility, HonestMotionAndQuickStopNeverLatch) {
  PlausibleRig rig;
  ASSERT_TRUE(rig.boot());
  const JointLimits limits;
  JointVector q = rig.master.feedback().q_actual_rad;
  // Every joint at half its speed and acceleration limits, and within the simulated drives' own
  // 3 rad/s (no following error), for 0.5 s; then a quick stop.
  JointVector qd = JointVector::Zero();
  for (int cycle = 0; cycle < 125; ++cycle) {
    qd = (qd + 0.5 * limits.qdd_max_radps2 * 0.004)
             .cwiseMin(0.5 * limits.qd_max_radps)
             .cwiseMin(JointVector::Constant(2.5));
    q += qd * 0.004;
    rig.step(q, true);
  }
  rig.master.quick_stop_all();
  for (int cycle = 0; cycle < 250; ++cycle) rig.step(q, true);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone)
      << drive_fault_name(rig.master.feedback().fault.kind);
}

TEST(SimDrivesPlausibility, ForgedPositionOutsideTheRangeLatchesInItsCycle) {
  PlausibleRig rig;
  ASSERT_TRUE(rig.boot());
  rig.forge(0, 0x0027, INT32_MAX);  // 1029 rad at 100:1 and 17 bits
  rig.step(rig.master.feedback().q_actual_rad, true);
  const DriveFault& f = rig.master.feedback().fault;
  EXPECT_EQ(f.kind, DriveFaultKind::kImplausibleFeedback);
  EXPECT_EQ(f.joint, 0);
  EXPECT_EQ(f.detected_at, rig.now);
}

TEST(SimDrivesPlausibility, JumpBeyondTheSpeedLimitLatches) {
  PlausibleRig rig;
  ASSERT_TRUE(rig.boot());
  // 0.1 rad further in one 4 ms cycle: 25 rad/s, inside the range.
  const JointUnits units(rig.config.joints[4]);
  const double q = rig.master.feedback().q_actual_rad[4] + 0.1;
  rig.forge(4, 0x0027, units.counts_from_rad(q));
  rig.step(rig.master.feedback().q_actual_rad, true);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kImplausibleFeedback);
  EXPECT_EQ(rig.master.feedback().fault.joint, 4);
}

TEST(SimDrivesPlausibility, EnabledWithoutTheEnableCommandLatches) {
  PlausibleRig rig;
  // Booted, never told to enable: switch on disabled.
  for (int cycle = 0; cycle < 250; ++cycle) rig.step(rig.master.feedback().q_actual_rad, false);
  ASSERT_TRUE(rig.master.feedback().booted);
  ASSERT_EQ(rig.master.feedback().joints[2].state, cia402::State::kSwitchOnDisabled);
  const JointUnits units(rig.config.joints[2]);
  rig.forge(2, 0x0027, units.counts_from_rad(rig.master.feedback().q_actual_rad[2]));
  rig.step(rig.master.feedback().q_actual_rad, false);
  EXPECT_FALSE(rig.master.feedback().all_enabled);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kImplausibleFeedback);
  EXPECT_EQ(rig.master.feedback().fault.joint, 2);
}

// In real time the drives sample when the SYNC arrives, the master stamps it with the cycle's
// clock read: a sender preempted in between (3 ms, as a loaded host does) makes one velocity
// 1.75 times and the next 0.25 times the true one. The master that reads the clock again after
// the SYNC knows its stamp was late and takes no speed or acceleration evidence from it; one
// that does not (the lockstep's nullptr) latches on the honest drive, which shows the case bites.
int faults_after_a_preempted_sync(bool bracket_syncs) {
  const DriveConfig config = plausible_config();
  sim::SimDriveSet drives{config, sim::SimDriveDynamics{}, SimRig::q0()};
  sim::VirtualClock clock;
  drives.bus().follow_clock(&clock);
  DriveMaster master{config, drives.port(), bracket_syncs ? &clock : nullptr};
  const JointLimits limits;
  JointVector q = SimRig::q0();
  JointVector qd = JointVector::Zero();
  TimeNs now = 0;
  int faults = 0;
  for (int cycle = 0; cycle < 500; ++cycle) {
    now += kCycle;
    const bool moving = master.feedback().all_enabled;
    if (moving) {
      // Up to 1.5 rad/s at half the acceleration limits, inside every joint's limits.
      qd = (qd + 0.5 * limits.qdd_max_radps2 * to_seconds(kCycle)).cwiseMin(1.5);
      q += qd * to_seconds(kCycle);
    }
    clock.reset(now);
    drives.advance(now);
    master.receive(now);
    if (moving && cycle % 50 == 0) clock.reset(now + 3 * kNsPerMs);  // preempted before sending
    master.transmit(now, moving ? q : master.feedback().q_actual_rad, true);
    if (master.feedback().fault.kind != DriveFaultKind::kNone) {
      ++faults;
      break;
    }
  }
  return faults;
}

TEST(SimDrivesPlausibility, APreemptedSyncIsNoEvidenceOfAJerk) {
  EXPECT_EQ(faults_after_a_preempted_sync(true), 0);
  EXPECT_EQ(faults_after_a_preempted_sync(false), 1);
}

}  // namespace
}  // namespace aca::test
