#include "firmware/control/supervisor.hpp"

#include <gtest/gtest.h>

namespace aca {
namespace {

using S = SupervisorState;
using E = SupervisorEvent;

Supervisor in_state(S target) {
  Supervisor s;
  if (target == S::kBoot) return s;
  s.handle(E::kBootComplete, 0, 0);
  if (target == S::kReady) return s;
  if (target == S::kFault) {
    s.handle(E::kDriveFault, 1, 1);
    return s;
  }
  s.handle(E::kStart, 1, 1);
  if (target == S::kSafeStop) s.handle(E::kStop, 2, 2);
  return s;
}

struct Case {
  S from;
  E event;
  S to;
};

// The whole table, including the events each state must ignore.
constexpr Case kCases[] = {
    {S::kBoot, E::kBootComplete, S::kReady},
    {S::kBoot, E::kStart, S::kBoot},
    {S::kBoot, E::kDriveBootTimeout, S::kFault},
    {S::kBoot, E::kBusOff, S::kFault},
    {S::kReady, E::kStart, S::kRun},
    {S::kReady, E::kStop, S::kSafeStop},
    {S::kReady, E::kResume, S::kReady},
    {S::kReady, E::kDriveBootTimeout, S::kFault},
    {S::kRun, E::kStop, S::kSafeStop},
    {S::kRun, E::kCameraLost, S::kSafeStop},
    {S::kRun, E::kCameraStalled, S::kSafeStop},
    {S::kRun, E::kDeadlineMissed, S::kSafeStop},
    {S::kRun, E::kInvalidInput, S::kSafeStop},
    {S::kRun, E::kDriveFault, S::kFault},
    {S::kRun, E::kHeartbeatLost, S::kFault},
    {S::kRun, E::kBusOff, S::kFault},
    {S::kRun, E::kFollowingError, S::kFault},
    {S::kRun, E::kStart, S::kRun},
    {S::kRun, E::kFaultReset, S::kRun},
    {S::kSafeStop, E::kResume, S::kRun},
    {S::kSafeStop, E::kStart, S::kSafeStop},
    {S::kSafeStop, E::kDriveFault, S::kFault},
    {S::kFault, E::kFaultReset, S::kReady},
    {S::kFault, E::kResume, S::kFault},
    {S::kFault, E::kStart, S::kFault},
};

TEST(Supervisor, TransitionTable) {
  for (const Case& c : kCases) {
    Supervisor s = in_state(c.from);
    ASSERT_EQ(s.state(), c.from);
    const bool changed = s.handle(c.event, 10, 10);
    EXPECT_EQ(s.state(), c.to) << to_string(c.from) << " + " << to_string(c.event);
    EXPECT_EQ(changed, c.from != c.to);
  }
}

TEST(Supervisor, RecordsEveryTransitionWithItsReason) {
  Supervisor s;
  s.handle(E::kBootComplete, 100, 0);
  s.handle(E::kStart, 200, 1);
  s.handle(E::kCameraStalled, 300, 2);
  ASSERT_EQ(s.transition_count(), 3);
  EXPECT_EQ(s.transition(2).from, S::kRun);
  EXPECT_EQ(s.transition(2).to, S::kSafeStop);
  EXPECT_EQ(s.transition(2).reason, E::kCameraStalled);
  EXPECT_EQ(s.transition(2).time, 300);
  ASSERT_TRUE(s.has_stop_reason());
  EXPECT_EQ(s.stop_reason(), E::kCameraStalled);
  EXPECT_FALSE(s.motion_allowed());
  EXPECT_TRUE(s.quick_stop_required());
}

TEST(Supervisor, LogKeepsTheNewestWhenFull) {
  Supervisor s = in_state(S::kRun);
  for (int i = 0; i < 100; ++i) {
    s.handle(E::kStop, i, static_cast<std::uint64_t>(i));
    s.handle(E::kResume, i, static_cast<std::uint64_t>(i));
  }
  EXPECT_EQ(s.transition_count(), 202);
  EXPECT_EQ(s.transition(Supervisor::kLogCapacity - 1).reason, E::kResume);
  EXPECT_EQ(s.transition(Supervisor::kLogCapacity - 1).time, 99);
}

}  // namespace
}  // namespace aca
