#include <gtest/gtest.h>

#include <cstdio>

#include "platform/memory/alloc_counter.hpp"
#include "tests/platform/sim/drives/sim_rig.hpp"

namespace aca::test {
namespace {

TEST(SimDrivesBoot, AllSixOperationEnabledWithinOneSecond) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const DriveFeedback& f = rig.master.feedback();
  const double enabled_s = to_seconds(f.all_enabled_at);
  std::printf("drives_enabled_s = %.3f (%d cycles)\n", enabled_s, rig.cycles);
  EXPECT_LT(enabled_s, 1.0);
  EXPECT_EQ(f.fault.kind, DriveFaultKind::kNone);
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_EQ(rig.drives.drive(j).state(), cia402::State::kOperationEnabled) << j;
    EXPECT_TRUE(rig.drives.drive(j).operational()) << j;
    EXPECT_EQ(f.joints[j].phase, DrivePhase::kOperational);
  }
  // Feedback in joint radians through gear, direction and offset: equals the drives' truth.
  EXPECT_LT((f.q_actual_rad - rig.drives.true_q_rad()).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((f.q_actual_rad - SimRig::q0()).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(f.counters.rx_unknown + f.counters.rx_malformed, 0u);
}

TEST(SimDrivesBoot, SurvivesLostSdoFramesByRetrying) {
  SimRig rig;
  // Request lost, then the client's abort and its retry: two timeouts, two retries.
  rig.drives.bus().drop_frames(3, 0x603);
  ASSERT_TRUE(rig.boot());
  EXPECT_EQ(rig.master.feedback().counters.sdo_retries, 2u);
  EXPECT_LT(to_seconds(rig.master.feedback().all_enabled_at), 1.0);
}

TEST(SimDrivesBoot, GivesUpAfterTheLastRetryAsBootTimeout) {
  SimRig rig;
  rig.drives.bus().drop_frames(1000, 0x603);  // node 3 never hears us
  EXPECT_FALSE(rig.boot(1.0));
  const DriveFault& fault = rig.master.feedback().fault;
  EXPECT_EQ(fault.kind, DriveFaultKind::kBootTimeout);
  EXPECT_EQ(fault.joint, 2);
  // Three attempts of sdo_timeout_s each (0.05 s), detected in the cycle the last one expired.
  EXPECT_NEAR(to_seconds(fault.detected_at), 3 * 0.05, 0.02);
  EXPECT_EQ(rig.master.feedback().joints[2].phase, DrivePhase::kFailed);
}

TEST(SimDrivesTracking, FollowsAMovingTargetAndReportsVelocity) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector start = rig.master.feedback().q_actual_rad;
  double max_err = 0.0;
  const double w = 2.0;  // rad/s: 0.2 rad amplitude -> 0.4 rad/s peak
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * to_seconds(kCycle);
    JointVector target = start + JointVector::Constant(0.2 * std::sin(w * t));
    rig.step(target, true);
    if (k > 50) {
      // The drive interpolates one SYNC behind the command.
      const double t_lag = t - to_seconds(kCycle);
      const JointVector expected = start + JointVector::Constant(0.2 * std::sin(w * t_lag));
      max_err = std::max(max_err, (rig.drives.true_q_rad() - expected).cwiseAbs().maxCoeff());
    }
  }
  std::printf("CSP tracking error vs the one-cycle-delayed command: %.2e rad\n", max_err);
  EXPECT_LT(max_err, 2e-3);
  const DriveFeedback& f = rig.master.feedback();
  EXPECT_EQ(f.fault.kind, DriveFaultKind::kNone);
  const double t = 1000 * to_seconds(kCycle);
  const double v_expected = 0.2 * w * std::cos(w * (t - 2 * to_seconds(kCycle)));
  EXPECT_NEAR(f.velocity_rad_s[0], v_expected, 0.02);
}

TEST(SimDrivesMemory, NoAllocationInSteadyState) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector start = rig.master.feedback().q_actual_rad;
  const std::uint64_t before = memory::counted_allocations();
  memory::arm_allocation_counter();
  for (int k = 0; k < 2000; ++k) {
    rig.step(start + JointVector::Constant(0.1 * std::sin(0.01 * k)), true);
  }
  memory::disarm_allocation_counter();
  EXPECT_EQ(memory::counted_allocations() - before, 0u);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
}

}  // namespace
}  // namespace aca::test

namespace aca::test {
namespace {

// No voltage on a motor before a start (a dry run): switch on disabled, not switched on.
TEST(SimDrivesBoot, WithoutEnableTheDrivesWaitSwitchOnDisabled) {
  SimRig rig;
  for (int n = 0; n < 100; ++n) rig.step(rig.master.feedback().q_actual_rad, false);
  EXPECT_TRUE(rig.master.feedback().booted);
  EXPECT_FALSE(rig.master.feedback().all_enabled);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
  for (int j = 0; j < kArmJoints; ++j)
    EXPECT_EQ(rig.drives.drive(j).state(), cia402::State::kSwitchOnDisabled) << j;
  ASSERT_TRUE(rig.boot(3.0));  // enable then brings them up
}

TEST(SimDrivesBoot, TwoRunsAreBitIdentical) {
  SimRig a;
  SimRig b;
  for (int n = 0; n < 400; ++n) {
    JointVector target = a.master.feedback().q_actual_rad;
    if (a.master.feedback().all_enabled) target[1] += 0.001;
    a.step(target, true);
    b.step(target, true);
  }
  EXPECT_EQ(a.drives.true_q_rad(), b.drives.true_q_rad());
  EXPECT_EQ(a.master.feedback().q_actual_rad, b.master.feedback().q_actual_rad);
  EXPECT_EQ(a.master.feedback().counters.rx_frames, b.master.feedback().counters.rx_frames);
}

}  // namespace
}  // namespace aca::test

namespace aca::test {
namespace {

// Service data while operational (aca commission): 0x6063 read by SDO beside the TPDOs, refused
// before the drive is operational; a drive with its polarity inverted reports the encoder the
// other way round from 0x6064.
TEST(SimDrivesServiceData, ReadsTheEncoderInternalValueWhileOperational) {
  SimRig rig;
  EXPECT_FALSE(rig.master.request_upload(1, cia402::kPositionActualInternal, 0, rig.now));
  rig.drives.drive(1).set_polarity_inverted(true);
  ASSERT_TRUE(rig.boot());
  ASSERT_TRUE(rig.master.request_upload(1, cia402::kPositionActualInternal, 0, rig.now));
  for (int k = 0; k < 5 && rig.master.upload_status(1) != canopen::SdoClient::Status::kDone; ++k)
    rig.step(rig.master.feedback().q_actual_rad, true);
  ASSERT_EQ(rig.master.upload_status(1), canopen::SdoClient::Status::kDone);
  const JointUnits units(rig.config.joints[1]);
  const auto internal = static_cast<std::int32_t>(rig.master.upload_value(1));
  const std::int32_t reported = units.counts_from_rad(rig.master.feedback().q_actual_rad[1]);
  EXPECT_NE(reported, 0);
  EXPECT_NEAR(internal, -reported, 2);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
}

}  // namespace
}  // namespace aca::test
