// Scripted situations at the firmware level: the rule engine and the planners in a kinematic
// cell (cell.hpp). Case 1, 2, 3, blocked and leaving, with the expected action sequences, the
// Fig. 7 equality of components, the separation, and zero heap in the loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cell.hpp"
#include "firmware/planning/plan_common.hpp"
#include "platform/memory/alloc_counter.hpp"

namespace aca::test {
namespace {

using Eigen::Vector3d;

struct RunLog {
  std::vector<AvoidAction> sequence;
  double min_separation_m = 1e9;
  std::uint64_t allocations = 0;
  std::uint32_t replans = 0;
};

// Runs `seconds` of the cell with the person moving at v(t); records distinct actions.
template <typename Velocity>
RunLog run(Cell& cell, HumanEstimate& h, double seconds, Velocity velocity, RunLog r = {}) {
  std::array<AvoidAction, 4096> seq{};
  int n = 0;
  static const bool trace = std::getenv("ACA_SCENARIO_TRACE") != nullptr;
  const std::uint64_t before = memory::counted_allocations();
  memory::arm_allocation_counter();
  const int cycles = static_cast<int>(std::lround(seconds / Cell::kDt));
  for (int i = 0; i < cycles; ++i) {
    const PlanStep s = cell.cycle(&h);
    const AvoidAction a = cell.last_decision().action;
    if (trace && cell.last_decision().changed) {
      const Situation& st = cell.last_input().situation;
      std::printf("  t %.3f -> %s (%s) sep %.3f approach %.3f clearance %.3f cond 0x%x\n",
                  cell.now_s(), action_name(a), rule_name(cell.last_decision().rule),
                  st.separation_m, st.approach_speed_mps, st.path_clearance_m,
                  cell.last_decision().conditions);
    }
    if (n == 0 || seq[static_cast<std::size_t>(n - 1)] != a) {
      if (n < static_cast<int>(seq.size())) seq[static_cast<std::size_t>(n++)] = a;
    }
    r.min_separation_m = std::min(r.min_separation_m, s.separation_m);
    r.replans = s.replans;
    const Vector3d v = velocity(cell.now_s());
    move_person(h, v, Cell::kDt);
  }
  memory::disarm_allocation_counter();
  r.allocations += memory::counted_allocations() - before;
  for (int i = 0; i < n; ++i) {
    if (r.sequence.empty() || r.sequence.back() != seq[static_cast<std::size_t>(i)]) {
      r.sequence.push_back(seq[static_cast<std::size_t>(i)]);
    }
  }
  return r;
}

void report(const char* what, const RunLog& r);

std::string names(const std::vector<AvoidAction>& s) {
  std::string out;
  for (AvoidAction a : s) out += std::string(action_name(a)) + " ";
  return out;
}

void report(const char* what, const RunLog& r) {
  std::printf("%s: %smin separation %.3f m, replans %u\n", what, names(r.sequence).c_str(),
              r.min_separation_m, r.replans);
}

bool contains(const std::vector<AvoidAction>& s, AvoidAction a) {
  return std::find(s.begin(), s.end(), a) != s.end();
}

// Index of the first occurrence (or size).
std::size_t first(const std::vector<AvoidAction>& s, AvoidAction a) {
  return static_cast<std::size_t>(std::find(s.begin(), s.end(), a) - s.begin());
}

TEST(Scenario, FastApproachKeepsAwayWithTheHumansApproachComponent) {
  Cell cell(Strategy::kExpert);
  HumanEstimate h = standing_person({2.0, 0.0, 0.3}, Vector3d(-0.5, 0, 0));
  const auto walk = [](double t) -> Vector3d {
    return t < 2.0 ? Vector3d(-0.5, 0, 0) : Vector3d(Vector3d::Zero());
  };
  // Compare the arm's component along the human-robot line with the human's approach component
  // on every KEEP_AWAY cycle while the person walks.
  int compared = 0;
  double worst = 0.0, sum_robot = 0.0, sum_human = 0.0;
  double keep_away_since_s = -1.0;
  // The arm needs a moment to reach the human's speed: its joints accelerate within qdd_max
  // (firmware/robot/joint_motion_limits.hpp). Compare once that ramp is over.
  constexpr double kRampS = 0.25;
  RunLog r;
  for (int i = 0; i < 500; ++i) {
    r = run(cell, h, Cell::kDt, walk, r);
    const PlanInput& in = cell.last_input();
    if (cell.last_decision().action != AvoidAction::kKeepAway) {
      keep_away_since_s = -1.0;
      continue;
    }
    if (keep_away_since_s < 0.0) keep_away_since_s = cell.now_s();
    if (cell.now_s() - keep_away_since_s < kRampS || cell.now_s() > 1.95) continue;
    if (!in.situation.pair.valid || in.situation.approach_speed_mps < 0.3) continue;
    LinkFrames f;
    forward_kinematics(cell.model(), in.scene.q_rad, f);
    const auto j =
        planning::point_jacobian3(f, in.situation.pair.link, in.situation.pair.p_robot_base_m);
    const double away = (j * cell.planner().last_qd_radps).dot(in.situation.pair.n_base);
    worst = std::max(worst, std::abs(away - in.situation.approach_speed_mps));
    sum_robot += away;
    sum_human += in.situation.approach_speed_mps;
    ++compared;
  }
  report("fast approach", r);
  EXPECT_TRUE(contains(r.sequence, AvoidAction::kKeepAway)) << names(r.sequence);
  EXPECT_EQ(r.sequence.front(), AvoidAction::kContinue);
  EXPECT_GT(compared, 50);
  // Within 8 % on average; a single cycle lags by up to ~0.35 m/s while the human speeds up
  // faster than the arm's joint acceleration limits let it follow.
  EXPECT_NEAR(sum_robot / sum_human, 1.0, 0.08) << "mean ratio over " << compared << " cycles";
  EXPECT_LT(worst, 0.4);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m) << names(r.sequence);
  EXPECT_EQ(r.allocations, 0u);
}

TEST(Scenario, SlowApproachBypassesTheSphereAndKeepsTheSeparation) {
  Cell cell(Strategy::kExpert);
  HumanEstimate h = standing_person({1.6, 0.0, 0.3}, Vector3d(-0.15, 0, 0));
  const auto walk = [](double t) -> Vector3d {
    return t < 4.0 ? Vector3d(-0.15, 0, 0) : Vector3d(Vector3d::Zero());
  };
  const RunLog r = run(cell, h, 6.0, walk);
  report("slow approach", r);
  EXPECT_TRUE(contains(r.sequence, AvoidAction::kBypassSphere)) << names(r.sequence);
  EXPECT_FALSE(contains(r.sequence, AvoidAction::kKeepAway)) << names(r.sequence);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m) << names(r.sequence);
  EXPECT_EQ(r.allocations, 0u);
}

TEST(Scenario, StaticHumanOnThePathIsBypassedAroundTheBody) {
  Cell cell(Strategy::kExpert);
  // Standing still beside the path's far segment (y = 0.3 .. -0.3 at x = 0.7, z = 0.6).
  HumanEstimate h = standing_person({1.15, 0.0, 0.25}, Vector3d::Zero());
  const RunLog r = run(cell, h, 8.0, [](double) -> Vector3d { return Vector3d::Zero(); });
  report("static human", r);
  EXPECT_TRUE(contains(r.sequence, AvoidAction::kBypassBody)) << names(r.sequence);
  EXPECT_FALSE(contains(r.sequence, AvoidAction::kKeepAway)) << names(r.sequence);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m) << names(r.sequence);
  EXPECT_EQ(r.allocations, 0u);
}

// Two forearms held still on either side of the flange, 0.25 m clear (between D_HR_min and
// d_safe): each side's eq. 22 constraint demands a retreat away from it, together they leave no
// feasible direction -> STOP; the person then walks away -> RETURN -> CONTINUE.
TEST(Scenario, BlockedOnBothSidesStopsThenReturnsWhenThePersonLeaves) {
  Cell cell(Strategy::kExpert);
  HumanEstimate h = standing_person({6.0, 6.0, 0.3}, Vector3d::Zero());
  const Vector3d f = cell.flange();
  const double gap = 0.26 + 0.06 + 0.05;  // surface gap + flange capsule + forearm radius
  h.cylinders[3] = BodyCylinder{f + Vector3d(0, gap, -0.3), f + Vector3d(0, gap, 0.4), 0.05};
  h.cylinders[6] = BodyCylinder{f + Vector3d(0, -gap, -0.3), f + Vector3d(0, -gap, 0.4), 0.05};
  RunLog r = run(cell, h, 1.0, [](double) -> Vector3d { return Vector3d::Zero(); });
  report("blocked", r);
  ASSERT_TRUE(contains(r.sequence, AvoidAction::kStop)) << names(r.sequence);
  EXPECT_EQ(cell.last_decision().action, AvoidAction::kStop);
  EXPECT_EQ(cell.last_decision().rule, RuleId::kBlockedStop);
  EXPECT_LT(cell.planner().last_qd_radps.norm(), 1e-9) << "held still";
  // The person walks off (+x): every cylinder moves.
  r = run(
      cell, h, 4.0, [](double) -> Vector3d { return Vector3d(0.8, 0, 0); }, r);
  report("blocked, then leaving", r);
  const std::size_t stop = first(r.sequence, AvoidAction::kStop);
  const std::size_t ret = first(r.sequence, AvoidAction::kReturn);
  ASSERT_LT(ret, r.sequence.size()) << names(r.sequence);
  EXPECT_GT(ret, stop);
  EXPECT_EQ(r.sequence.back(), AvoidAction::kContinue) << names(r.sequence);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m);
  EXPECT_EQ(r.allocations, 0u);
}

TEST(Scenario, LeavingReturnsToThePathAndContinues) {
  Cell cell(Strategy::kExpert);
  HumanEstimate h = standing_person({1.6, 0.0, 0.3}, Vector3d(-0.15, 0, 0));
  const auto script = [](double t) -> Vector3d {
    if (t < 4.0) return Vector3d(-0.15, 0, 0);
    if (t < 5.0) return Vector3d::Zero();
    return Vector3d(0.6, 0, 0);  // walks away
  };
  const RunLog r = run(cell, h, 12.0, script);
  report("leaving", r);
  const std::size_t avoid = std::min(first(r.sequence, AvoidAction::kBypassSphere),
                                     first(r.sequence, AvoidAction::kBypassBody));
  ASSERT_LT(avoid, r.sequence.size()) << names(r.sequence);
  const std::size_t ret = first(r.sequence, AvoidAction::kReturn);
  ASSERT_LT(ret, r.sequence.size()) << names(r.sequence);
  EXPECT_GT(ret, avoid);
  EXPECT_EQ(r.sequence.back(), AvoidAction::kContinue) << names(r.sequence);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m);
  EXPECT_GE(r.replans, 1u);
  EXPECT_EQ(r.allocations, 0u);
}

TEST(Scenario, FlaccoBaselineKeepsTheSeparationAndCountsReplans) {
  Cell cell(Strategy::kFlacco);
  HumanEstimate h = standing_person({1.6, 0.0, 0.3}, Vector3d(-0.15, 0, 0));
  const auto walk = [](double t) -> Vector3d {
    return t < 4.0 ? Vector3d(-0.15, 0, 0) : Vector3d(Vector3d::Zero());
  };
  const RunLog r = run(cell, h, 6.0, walk);
  report("flacco slow approach", r);
  EXPECT_GE(r.min_separation_m, cell.safety.params.d_hr_min_m);
  EXPECT_GE(r.replans, 1u);
  EXPECT_EQ(r.allocations, 0u);
}

// With the obstacle-velocity term the baseline keeps farther from a person walking straight at
// the arm (0.5 m/s for 1.4 s: he stops 0.9 m from the base) than with the
// distance-only magnitude.
TEST(Scenario, FlaccoVelocityTermKeepsFartherFromAnApproachingPerson) {
  const auto walk = [](double t) -> Vector3d {
    return t < 1.4 ? Vector3d(-0.5, 0, 0) : Vector3d(Vector3d::Zero());
  };
  double min_separation_m[2] = {};
  for (int with_term = 0; with_term < 2; ++with_term) {
    Cell cell(Strategy::kFlacco);
    cell.planning.flacco.obstacle_velocity_gain = with_term;
    cell.reconfigure();
    HumanEstimate h = standing_person({1.6, 0.0, 0.3}, Vector3d(-0.5, 0, 0));
    const RunLog r = run(cell, h, 5.0, walk);
    report(with_term ? "flacco with the velocity term" : "flacco distance only", r);
    EXPECT_EQ(r.allocations, 0u);
    min_separation_m[with_term] = r.min_separation_m;
  }
  EXPECT_GT(min_separation_m[1], min_separation_m[0]);
}

}  // namespace
}  // namespace aca::test
