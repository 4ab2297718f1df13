// The controller's stop ramp (the orderly shutdown's first step): each joint brakes at its own
// deceleration, never past standstill, and covers v^2 / 2a on the way.
#include "firmware/control/stop_ramp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace aca {
namespace {

TEST(StopRamp, EachJointBrakesAtItsDecelerationToStandstill) {
  JointVector q0 = JointVector::Zero();
  JointVector v;
  v << 1.0, -1.0, 0.5, 0.0, 2.0, -0.3;
  const JointVector a = JointVector::Constant(10.0);
  StopRamp ramp;
  ramp.start(q0, v, a);
  const double dt = 0.004;
  int steps = 0;
  JointVector previous = q0;
  double last_speed_j0 = 1.0;
  while (!ramp.stopped() && steps < 1000) {
    const JointVector q = ramp.step(dt);
    const double speed_j0 = std::abs(q[0] - previous[0]) / dt;
    EXPECT_LE(speed_j0, last_speed_j0 + 1e-12);  // never speeds up
    last_speed_j0 = speed_j0;
    previous = q;
    ++steps;
  }
  EXPECT_EQ(steps, 50);  // the fastest joint: 2 rad/s at 10 rad/s^2 in 4 ms steps
  // v^2 / 2a, less the discretisation: the last step's half period at most.
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_NEAR(ramp.q_rad()[j], v[j] * std::abs(v[j]) / (2 * a[j]), std::abs(v[j]) * dt / 2) << j;
  }
  const JointVector held = ramp.q_rad();
  EXPECT_EQ(ramp.step(dt), held);  // at standstill it holds
}

TEST(StopRamp, NonFiniteVelocityStopsAtOnce) {
  JointVector v = JointVector::Constant(0.5);
  v[2] = std::numeric_limits<double>::quiet_NaN();
  StopRamp ramp;
  ramp.start(JointVector::Zero(), v, JointVector::Constant(10.0));
  for (int n = 0; n < 20; ++n) ramp.step(0.004);
  EXPECT_TRUE(ramp.stopped());
  EXPECT_EQ(ramp.q_rad()[2], 0.0);
  EXPECT_TRUE(ramp.q_rad().allFinite());
}

}  // namespace
}  // namespace aca
