// Table 2's avoidance number: episodes + re-plans (firmware/control/avoidance_count.hpp), fed
// known sequences of (avoiding, the planner's cumulative re-plans) cycle by cycle.
#include "firmware/control/avoidance_count.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace aca {
namespace {

struct Cycle {
  bool avoiding;
  std::uint32_t planner_replans;  // cumulative, as PlanStep::replans
};

AvoidanceCounter feed(const std::vector<Cycle>& cycles) {
  AvoidanceCounter c;
  for (const Cycle& k : cycles) c.update(k.avoiding, k.planner_replans);
  return c;
}

TEST(AvoidanceCount, NothingCountsNothing) {
  const AvoidanceCounter c = feed({{false, 0}, {false, 0}});
  EXPECT_EQ(c.count(), 0u);
}

TEST(AvoidanceCount, AnEpisodeStartedByAPlanCountsOnce) {
  // The rule table's action leaves the path: one plan in the episode's first cycle.
  const AvoidanceCounter c = feed({{false, 0}, {true, 1}, {true, 1}, {false, 1}});
  EXPECT_EQ(c.episodes(), 1u);
  EXPECT_EQ(c.replans(), 0u);
  EXPECT_EQ(c.count(), 1u);
}

TEST(AvoidanceCount, AGuardEpisodeDoesNotSwallowALaterReplan) {
  // The guard bends the step first (no plan), the rule table acts two cycles later.
  const AvoidanceCounter c = feed({{false, 0}, {true, 0}, {true, 0}, {true, 1}, {false, 1}});
  EXPECT_EQ(c.episodes(), 1u);
  EXPECT_EQ(c.replans(), 1u);
  EXPECT_EQ(c.count(), 2u);
}

TEST(AvoidanceCount, KnownSequenceOfEpisodesAndReplans) {
  const std::vector<Cycle> cycles = {
      {false, 0},                          // on the path
      {true, 1},  {true, 1},  {true, 2},   // episode 1: KEEP_AWAY, then BYPASS_SPHERE (+1)
      {true, 4},  {false, 4},              // two plans in one cycle (+2), back on the path
      {false, 4}, {true, 4},  {true, 5},   // episode 2 by the guard, then a plan (+1)
      {false, 5}, {true, 6},  {false, 6},  // episode 3 with its own plan
      {true, 6},  {true, 6},  {false, 6},  // episode 4: the guard only
  };
  const AvoidanceCounter c = feed(cycles);
  EXPECT_EQ(c.episodes(), 4u);
  EXPECT_EQ(c.replans(), 4u);  // episode 1: 3 after its first, episode 2: 1
  EXPECT_EQ(c.count(), 8u);
}

TEST(AvoidanceCount, ReplansOffThePathAreNotAvoidance) {
  // A planner counter that moved while the arm followed its path (it does not today) adds none.
  const AvoidanceCounter c = feed({{false, 0}, {false, 2}, {true, 2}, {false, 2}});
  EXPECT_EQ(c.count(), 1u);
}

}  // namespace
}  // namespace aca
