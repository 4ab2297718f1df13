#include <gtest/gtest.h>

#include <cmath>

#include "firmware/drives/cia402.hpp"
#include "firmware/drives/joint_units.hpp"

namespace aca::test {
namespace {

using namespace cia402;

TEST(Cia402Statusword, StandardMasks) {
  // Values from CiA 402 table 30, with remote (bit 9) and unrelated bits set around them.
  EXPECT_EQ(decode_statusword(0x0000), State::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250), State::kSwitchOnDisabled);     // x1xx 0000, bit 4 noise
  EXPECT_EQ(decode_statusword(0x0231), State::kReadyToSwitchOn);      // x01x 0001
  EXPECT_EQ(decode_statusword(0x0233), State::kSwitchedOn);           // x01x 0011
  EXPECT_EQ(decode_statusword(0x1637), State::kOperationEnabled);     // x01x 0111
  EXPECT_EQ(decode_statusword(0x0217), State::kQuickStopActive);      // x00x 0111
  EXPECT_EQ(decode_statusword(0x021F), State::kFaultReactionActive);  // x0xx 1111
  EXPECT_EQ(decode_statusword(0x0208), State::kFault);                // x0xx 1000
  EXPECT_EQ(decode_statusword(0x0288), State::kFault);                // with warning bit
  for (State s : {State::kNotReadyToSwitchOn, State::kSwitchOnDisabled, State::kReadyToSwitchOn,
                  State::kSwitchedOn, State::kOperationEnabled, State::kQuickStopActive,
                  State::kFaultReactionActive, State::kFault}) {
    EXPECT_EQ(decode_statusword(statusword_bits(s)), s) << state_name(s);
  }
}

TEST(Cia402Controlword, StepsTowardsEnabled) {
  EXPECT_EQ(step_towards(State::kSwitchOnDisabled, Goal::kEnabled).controlword, 0x0006);
  EXPECT_EQ(step_towards(State::kReadyToSwitchOn, Goal::kEnabled).controlword, 0x0007);
  EXPECT_EQ(step_towards(State::kSwitchedOn, Goal::kEnabled).controlword, 0x000F);
  const Step at = step_towards(State::kOperationEnabled, Goal::kEnabled);
  EXPECT_EQ(at.controlword, 0x000F);
  EXPECT_TRUE(at.reached);
  EXPECT_EQ(step_towards(State::kOperationEnabled, Goal::kSwitchedOn).controlword, 0x0007);
  EXPECT_EQ(step_towards(State::kOperationEnabled, Goal::kQuickStop).controlword, 0x0002);
  EXPECT_TRUE(step_towards(State::kQuickStopActive, Goal::kQuickStop).reached);
  // Quick stop active is left only through switch on disabled (transition 12), and a fault
  // only by an explicit fault reset: never by this function.
  EXPECT_EQ(step_towards(State::kQuickStopActive, Goal::kEnabled).controlword, 0x0000);
  EXPECT_EQ(step_towards(State::kFault, Goal::kEnabled).controlword, 0x0000);
  EXPECT_FALSE(step_towards(State::kFault, Goal::kEnabled).reached);
}

TEST(JointUnits, GearDirectionOffset) {
  JointDriveConfig c;
  c.gear_ratio = 100.0;
  c.encoder_counts_per_rev = 131072;
  c.direction = -1;
  c.offset_rad = 0.5;
  const JointUnits u(c);
  // Half a joint turn past the offset = 50 motor turns = 6553600 counts, negative direction.
  EXPECT_EQ(u.counts_from_rad(0.5 + M_PI), -6553600);
  EXPECT_NEAR(u.rad_from_counts(-6553600), 0.5 + M_PI, 1e-12);
  EXPECT_EQ(u.counts_from_rad(0.5), 0);
  EXPECT_NEAR(u.rad_per_count(), -2 * M_PI / 13107200.0, 1e-18);
  EXPECT_EQ(u.counts_from_rad(1e9), INT32_MIN);  // saturates (direction -1)
  EXPECT_EQ(u.counts_from_rad(NAN), INT32_MAX);
  for (double q : {-2.9, -0.1, 0.0, 1.234, 3.0}) {
    EXPECT_NEAR(u.rad_from_counts(u.counts_from_rad(q)), q, std::abs(u.rad_per_count()));
  }
}

}  // namespace
}  // namespace aca::test
