// Every rule transition of the expert system, the hysteresis of its thresholds, the dwell time
// of its de-escalations, and a chatter test.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/safety/rule_table.hpp"

namespace aca {
namespace {

constexpr double kDt = 0.004;

SituationFacts far_away() {
  SituationFacts f;
  f.human_present = true;
  f.separation_m = 2.0;
  f.human_speed_mps = 0.5;
  return f;
}
SituationFacts fast_near() {
  SituationFacts f = far_away();
  f.separation_m = 0.4;
  f.approach_speed_mps = 0.5;
  return f;
}
SituationFacts slow_near() {
  SituationFacts f = fast_near();
  f.approach_speed_mps = 0.1;
  f.human_speed_mps = 0.1;
  return f;
}
SituationFacts static_near_impeding() {
  SituationFacts f = slow_near();
  f.approach_speed_mps = 0.0;
  f.human_speed_mps = 0.0;
  f.impedes_path = true;
  return f;
}
SituationFacts leaving() {
  SituationFacts f = far_away();
  f.separation_m = 0.45;
  f.approach_speed_mps = -0.3;
  f.human_speed_mps = 0.3;
  f.on_path = false;
  return f;
}

class RuleTableTest : public ::testing::Test {
 protected:
  void SetUp() override { engine.configure(config); }
  // Runs `facts` for `seconds`; returns the last decision.
  RuleDecision run(const SituationFacts& facts, double seconds) {
    RuleDecision d;
    const int n = std::max(1, static_cast<int>(std::lround(seconds / kDt)));
    for (int i = 0; i < n; ++i) {
      d = engine.evaluate(facts, t);
      t += kDt;
    }
    return d;
  }
  // Runs `facts` until the action changes (at most `seconds`); returns that decision.
  RuleDecision run_until_change(const SituationFacts& facts, double seconds) {
    RuleDecision d;
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) {
      d = engine.evaluate(facts, t);
      t += kDt;
      if (d.changed) break;
    }
    return d;
  }
  SafetyConfig config;
  RuleEngine engine;
  double t = 0.0;
};

TEST_F(RuleTableTest, FarAwayContinues) {
  const RuleDecision d = run(far_away(), 0.1);
  EXPECT_EQ(d.action, AvoidAction::kContinue);
  EXPECT_EQ(d.rule, RuleId::kDefaultContinue);
}

TEST_F(RuleTableTest, FastApproachKeepsAway_Case1) {
  const RuleDecision d = run(fast_near(), kDt);
  EXPECT_EQ(d.action, AvoidAction::kKeepAway);
  EXPECT_EQ(d.rule, RuleId::kFastKeepAway);
  EXPECT_TRUE(d.changed);
}

TEST_F(RuleTableTest, FastButFarContinues) {
  SituationFacts f = fast_near();
  f.separation_m = config.rules.d_obs_m + 0.01;
  EXPECT_EQ(run(f, 0.1).action, AvoidAction::kContinue);
}

// The near zone is the paper's D_obs; S_p (about 1 m for a person moving near the arm) is the
// separation guard's to hold, not a wider zone of the rule table's.
TEST_F(RuleTableTest, TheNearZoneIsDObsAndItsBandOnly) {
  SituationFacts f = fast_near();
  f.separation_m = config.rules.d_obs_m - 0.01;
  EXPECT_EQ(run(f, kDt).action, AvoidAction::kKeepAway);
  f.separation_m = config.rules.d_obs_m + config.rules.distance_band_m - 0.01;
  EXPECT_EQ(run(f, kDt).action, AvoidAction::kKeepAway) << "inside the band it stays near";
  f.separation_m = config.rules.d_obs_m + config.rules.distance_band_m + 0.01;
  EXPECT_NE(run(f, 1.0).action, AvoidAction::kKeepAway);
}

TEST_F(RuleTableTest, SlowApproachBypassesTheSphere_Case2) {
  const RuleDecision d = run(slow_near(), kDt);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  EXPECT_EQ(d.rule, RuleId::kSlowBypassSphere);
}

TEST_F(RuleTableTest, MovingHumanInTheWayBypassesTheSphere) {
  SituationFacts f = slow_near();
  f.approach_speed_mps = -0.01;  // sideways
  f.impedes_path = true;
  const RuleDecision d = run(f, kDt);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  EXPECT_EQ(d.rule, RuleId::kMovingImpedesSphere);
}

TEST_F(RuleTableTest, StaticHumanInTheWayBypassesTheBody_Case3) {
  const RuleDecision d = run(static_near_impeding(), kDt);
  EXPECT_EQ(d.action, AvoidAction::kBypassBody);
  EXPECT_EQ(d.rule, RuleId::kStaticBypassBody);
}

TEST_F(RuleTableTest, StaticHumanNotInTheWayIsIgnored) {
  SituationFacts f = static_near_impeding();
  f.impedes_path = false;
  EXPECT_EQ(run(f, 0.5).action, AvoidAction::kContinue);
}

TEST_F(RuleTableTest, SuddenAccelerationSwitchesCase2ToCase1AtOnce) {
  run(slow_near(), 0.5);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassSphere);
  const RuleDecision d = run(fast_near(), kDt);
  EXPECT_EQ(d.action, AvoidAction::kKeepAway);
  EXPECT_EQ(d.rule, RuleId::kFastKeepAway);
}

TEST_F(RuleTableTest, SuddenAccelerationSwitchesCase3ToCase1AtOnce) {
  run(static_near_impeding(), 0.5);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassBody);
  EXPECT_EQ(run(fast_near(), kDt).action, AvoidAction::kKeepAway);
}

TEST_F(RuleTableTest, StaticHumanStartingToMoveSwitchesCase3ToCase2AtOnce) {
  run(static_near_impeding(), 0.5);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassBody);
  SituationFacts f = slow_near();
  f.impedes_path = true;
  const RuleDecision d = run(f, kDt);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
}

TEST_F(RuleTableTest, SlowingDownSwitchesCase1ToCase2AfterTheDwell) {
  run(fast_near(), 0.2);
  SituationFacts f = slow_near();
  RuleDecision d = run(f, config.rules.min_dwell_s - 0.02);
  EXPECT_EQ(d.action, AvoidAction::kKeepAway);
  EXPECT_EQ(d.rule, RuleId::kDwellHold);
  EXPECT_EQ(d.requested, AvoidAction::kBypassSphere);
  d = run(f, 0.04);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
}

TEST_F(RuleTableTest, StoppingHumanSwitchesCase2ToCase3AfterTheDwell) {
  run(slow_near(), 0.2);
  RuleDecision d = run(static_near_impeding(), config.rules.min_dwell_s - 0.02);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  d = run(static_near_impeding(), 0.04);
  EXPECT_EQ(d.action, AvoidAction::kBypassBody);
}

TEST_F(RuleTableTest, BlockedStopsFromAnyActionAtOnce) {
  for (const SituationFacts& start :
       {far_away(), fast_near(), slow_near(), static_near_impeding()}) {
    engine.reset();
    run(start, 0.5);
    SituationFacts f = start;
    f.all_blocked = true;
    const RuleDecision d = run(f, kDt);
    EXPECT_EQ(d.action, AvoidAction::kStop);
    EXPECT_EQ(d.rule, RuleId::kBlockedStop);
  }
}

TEST_F(RuleTableTest, UnblockedReturnsAfterTheDwellOnceTheHumanLeaves) {
  SituationFacts f = static_near_impeding();
  f.all_blocked = true;
  run(f, 0.5);
  ASSERT_EQ(engine.action(), AvoidAction::kStop);
  // Still blocked-free but the human stays in the way: case 3 (a lower rank, after the dwell).
  f.all_blocked = false;
  EXPECT_EQ(run(f, 0.1).action, AvoidAction::kStop);
  EXPECT_EQ(run(f, config.rules.min_dwell_s).action, AvoidAction::kBypassBody);
  // Leaves.
  EXPECT_EQ(run(leaving(), config.rules.min_dwell_s + 0.01).action, AvoidAction::kReturn);
}

TEST_F(RuleTableTest, ArmClearButHumanStillApproachingKeepsBypassingTheSphere) {
  run(slow_near(), 0.5);
  SituationFacts f = slow_near();
  f.separation_m = 1.0;  // the APF took the arm out of the zone
  const RuleDecision d = run(f, config.rules.min_dwell_s + 0.1);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  EXPECT_EQ(d.rule, RuleId::kApproachingKeepSphere);
}

TEST_F(RuleTableTest, ArmClearButHumanStillInTheWayKeepsBypassing) {
  run(slow_near(), 0.5);
  SituationFacts f = slow_near();
  f.separation_m = 1.0;
  f.approach_speed_mps = -0.05;  // moving, not approaching, still in the way
  f.impedes_path = true;
  RuleDecision d = run(f, config.rules.min_dwell_s + 0.1);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  EXPECT_EQ(d.rule, RuleId::kImpedingKeepSphere);
  f.human_speed_mps = 0.0;  // stands still in the way: case 3 around the body
  f.approach_speed_mps = 0.0;
  d = run_until_change(f, config.rules.min_dwell_s + 0.1);
  EXPECT_EQ(d.action, AvoidAction::kBypassBody);
  EXPECT_EQ(d.rule, RuleId::kImpedingKeepBody);
}

TEST_F(RuleTableTest, BreachKeepsAwayEvenWhenTheHumanIsStatic) {
  SituationFacts f = static_near_impeding();
  f.separation_m = config.params.d_hr_min_m - 0.01;
  const RuleDecision d = run(f, kDt);
  EXPECT_EQ(d.action, AvoidAction::kKeepAway);
  EXPECT_EQ(d.rule, RuleId::kBreachKeepAway);
}

TEST_F(RuleTableTest, LeavingReturnsThenContinuesOnThePath) {
  run(slow_near(), 0.5);
  RuleDecision d = run_until_change(leaving(), config.rules.min_dwell_s + 0.01);
  EXPECT_EQ(d.action, AvoidAction::kReturn);
  EXPECT_EQ(d.rule, RuleId::kClearReturn);
  EXPECT_GE(t, 0.5 + config.rules.min_dwell_s - kDt);
  d = run(leaving(), 1.0);  // not yet on the path
  EXPECT_EQ(d.action, AvoidAction::kReturn);
  EXPECT_EQ(d.rule, RuleId::kReturning);
  SituationFacts back = far_away();
  back.on_path = true;
  d = run_until_change(back, config.rules.min_dwell_s + 0.01);
  EXPECT_EQ(d.action, AvoidAction::kContinue);
  EXPECT_EQ(d.rule, RuleId::kReturnDone);
  EXPECT_EQ(engine.entries()[static_cast<int>(AvoidAction::kReturn)], 1u);
}

TEST_F(RuleTableTest, HumanComingBackDuringReturnIsAvoidedAgain) {
  run(slow_near(), 0.5);
  run(leaving(), 1.0);
  ASSERT_EQ(engine.action(), AvoidAction::kReturn);
  EXPECT_EQ(run(fast_near(), kDt).action, AvoidAction::kKeepAway);
}

TEST_F(RuleTableTest, PersonVanishingReturns) {
  run(fast_near(), 0.2);
  SituationFacts gone;
  gone.on_path = false;
  EXPECT_EQ(run(gone, config.rules.min_dwell_s + 0.01).action, AvoidAction::kReturn);
}

TEST_F(RuleTableTest, SpeedThresholdHasHysteresis) {
  SituationFacts f = fast_near();
  f.approach_speed_mps = config.params.v_h_danger_mps + 0.001;
  run(f, kDt);
  ASSERT_TRUE(engine.conditions() & kFast);
  f.approach_speed_mps = config.params.v_h_danger_mps - 0.5 * config.rules.speed_band_mps;
  run(f, kDt);
  EXPECT_TRUE(engine.conditions() & kFast) << "inside the band: still fast";
  f.approach_speed_mps = config.params.v_h_danger_mps - 1.5 * config.rules.speed_band_mps;
  run(f, kDt);
  EXPECT_FALSE(engine.conditions() & kFast);
}

TEST_F(RuleTableTest, DistanceThresholdHasHysteresis) {
  SituationFacts f = slow_near();
  f.separation_m = config.rules.d_obs_m - 0.001;
  run(f, kDt);
  ASSERT_TRUE(engine.conditions() & kNear);
  f.separation_m = config.rules.d_obs_m + 0.5 * config.rules.distance_band_m;
  run(f, kDt);
  EXPECT_TRUE(engine.conditions() & kNear);
  f.separation_m = config.rules.d_obs_m + 1.5 * config.rules.distance_band_m;
  run(f, kDt);
  EXPECT_FALSE(engine.conditions() & kNear);
}

TEST_F(RuleTableTest, FirstMatchIsTablePriority) {
  // Fast, near, blocked and breached at once: the blocked row is first.
  const std::uint16_t all = kPresent | kFast | kApproaching | kNear | kBreach | kBlocked | kImpedes;
  EXPECT_EQ(first_match(all, AvoidAction::kContinue).id, RuleId::kBlockedStop);
  EXPECT_EQ(first_match(all & ~kBlocked, AvoidAction::kContinue).id, RuleId::kBreachKeepAway);
  EXPECT_EQ(first_match(0, AvoidAction::kBypassBody).id, RuleId::kClearReturn);
  EXPECT_EQ(first_match(0, AvoidAction::kContinue).id, RuleId::kDefaultContinue);
  for (int i = 0; i <= kRuleCount; ++i) EXPECT_NE(rule_name(static_cast<RuleId>(i)), nullptr);
}

// A person hovering at the speed threshold: approach speed 0.2 m/s +- 0.06 at 2.5 Hz plus
// noise, near the arm, for 20 s. Without hysteresis and dwell it would cross the threshold ~100
// times; the arm may change its action at most a couple of times.
TEST_F(RuleTableTest, HoveringAtTheSpeedThresholdDoesNotChatter) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  SituationFacts f = slow_near();
  int crossings = 0;
  bool above = false;
  for (int i = 0; i < 5000; ++i) {
    f.approach_speed_mps = 0.2 + 0.06 * std::sin(2 * M_PI * 2.5 * t) + noise(rng);
    f.human_speed_mps = std::abs(f.approach_speed_mps);
    if ((f.approach_speed_mps > 0.2) != above) ++crossings, above = !above;
    engine.evaluate(f, t);
    t += kDt;
  }
  EXPECT_GT(crossings, 90);
  EXPECT_LE(engine.switches(), 2u) << "crossings " << crossings;
}

// The same at the distance threshold with a slow-moving person.
TEST_F(RuleTableTest, HoveringAtTheProtectiveDistanceDoesNotChatter) {
  SituationFacts f = slow_near();
  for (int i = 0; i < 5000; ++i) {
    f.separation_m = config.rules.d_obs_m + 0.03 * std::sin(2 * M_PI * 1.0 * t);
    engine.evaluate(f, t);
    t += kDt;
  }
  EXPECT_LE(engine.switches(), 2u);
}

// A person standing in the way whose body speed flickers across the "static" thresholds (0.05 on,
// 0.07 off) at random every 0.3-2 s, as a standing person's does on the sensors: case 3 <-> case 2
// flipped every second (issue 14: 33 actions in 22.8 s). At most one change per 5 s now.
TEST_F(RuleTableTest, StandingPersonWithAFlickeringStaticReadingDoesNotChatter) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> hold_s(0.3, 2.0);
  SituationFacts f = static_near_impeding();
  run(f, 1.0);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassBody);
  const std::uint32_t before = engine.switches();
  const double end = t + 20.0;
  bool moving = false;
  while (t < end) {
    f.human_speed_mps = moving ? 0.08 : 0.04;
    run(f, hold_s(rng));
    moving = !moving;
  }
  EXPECT_LE(engine.switches() - before, 4u);
  // The flicker's first "moving" reading was taken at once: case 3 -> case 2 is not delayed.
  EXPECT_EQ(engine.action(), AvoidAction::kBypassSphere);
}

// Case 3, then the flip-flop: case 2 (static off), relaxed back into case 3 after the plain
// dwell, and out to case 2 again.
class ReentryTest : public RuleTableTest {
 protected:
  static SituationFacts body() { return static_near_impeding(); }
  static SituationFacts sphere() {
    SituationFacts f = static_near_impeding();
    f.human_speed_mps = 0.1;  // "static" off: case 2
    return f;
  }
  void flip_flop() {
    run(body(), 1.0);
    run(sphere(), 0.1);
    run(body(), config.rules.min_dwell_s + 0.1);
    ASSERT_EQ(engine.action(), AvoidAction::kBypassBody);
    run(sphere(), 0.1);
    ASSERT_EQ(engine.action(), AvoidAction::kBypassSphere);
  }
};

// The re-entry dwell only ever delays relaxing: after a flip-flop, every escalation is still
// taken in the cycle it is asked for.
TEST_F(ReentryTest, NeverDelaysAnEscalation) {
  flip_flop();
  run(body(), 1.0);  // re-entry of case 3 waits ...
  EXPECT_EQ(engine.action(), AvoidAction::kBypassSphere);
  RuleDecision d = engine.evaluate(fast_near(), t);  // ... an escalation does not
  EXPECT_TRUE(d.changed);
  EXPECT_EQ(d.action, AvoidAction::kKeepAway);
  SituationFacts blocked = fast_near();
  blocked.all_blocked = true;
  d = engine.evaluate(blocked, t += kDt);
  EXPECT_TRUE(d.changed);
  EXPECT_EQ(d.action, AvoidAction::kStop);
}

// Re-entering a flip-flopped action waits reentry_dwell_s ...
TEST_F(ReentryTest, WithinTheEpisodeWaitsTheLongerDwell) {
  flip_flop();
  const double start = t;
  const RuleDecision d = run_until_change(body(), 2 * config.rules.reentry_dwell_s);
  ASSERT_TRUE(d.changed);
  EXPECT_EQ(d.action, AvoidAction::kBypassBody);
  EXPECT_NEAR(t - start, config.rules.reentry_dwell_s, 2 * kDt);
}

// ... until the episode ends: back on the path (CONTINUE), the next one starts afresh.
TEST_F(ReentryTest, ANewEpisodeWaitsThePlainDwell) {
  flip_flop();
  SituationFacts gone = far_away();
  gone.on_path = true;
  run(gone, 2 * config.rules.min_dwell_s + 0.1);  // RETURN, then CONTINUE
  ASSERT_EQ(engine.action(), AvoidAction::kContinue);
  flip_flop();  // its first relaxation into case 3 already waited only the plain dwell
}

// RETURN is no flip-flop action: a person who came back for a moment and leaves again gets the
// arm back on its path after the plain dwell.
TEST_F(RuleTableTest, ReturnAfterTheHumanLeavesNeverWaitsTheReentryDwell) {
  run(slow_near(), 0.5);
  run(leaving(), config.rules.min_dwell_s + 0.1);
  ASSERT_EQ(engine.action(), AvoidAction::kReturn);
  run(slow_near(), 0.1);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassSphere);
  const double start = t;
  const RuleDecision d = run_until_change(leaving(), 1.0);
  ASSERT_TRUE(d.changed);
  EXPECT_EQ(d.action, AvoidAction::kReturn);
  EXPECT_NEAR(t - start, config.rules.min_dwell_s, 2 * kDt);
}

// An action entered by escalating is no flip-flop: re-entering it after a short escalation (a
// person who speeds up for a moment in case 2) waits only the plain dwell.
TEST_F(RuleTableTest, ReentryOfAnActionEnteredByEscalatingWaitsThePlainDwell) {
  run(slow_near(), 0.5);
  ASSERT_EQ(engine.action(), AvoidAction::kBypassSphere);
  run(fast_near(), 0.2);
  ASSERT_EQ(engine.action(), AvoidAction::kKeepAway);
  const double start = t;
  const RuleDecision d = run_until_change(slow_near(), 1.0);
  ASSERT_TRUE(d.changed);
  EXPECT_EQ(d.action, AvoidAction::kBypassSphere);
  EXPECT_NEAR(t - start, config.rules.min_dwell_s, 2 * kDt);
}

}  // namespace
}  // namespace aca
