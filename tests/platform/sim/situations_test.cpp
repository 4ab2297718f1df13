// The suite's situations (issue 14 part 3, platform/sim/scenario_suite.hpp): a modest suite holds
// every situation and every fault kind, and each situation's script does what it claims, in the
// suite's draws and in its scenario file (scenarios/situation_<situation>.toml), which is a suite
// run written by `aca sim --suite --only K --write-scenario`.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "platform/config/config_loader.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

using sim::Situation;
using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;

Config sim_config() {
  return *config::load_config(test::source_dir() + "/config/sim.toml").config;
}

Eigen::Vector2d hip_at(const sim::ScriptedHuman& h, double t_s) {
  return h.at(t_s).joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))].head<2>();
}

// The fastest speed of a joint over [from, to], sampled every millisecond.
double peak_speed(const sim::ScriptedHuman& h, Joint joint, double from_s, double to_s) {
  double v = 0.0;
  for (double t = from_s; t <= to_s; t += 1e-3) {
    v = std::max(v, h.at(t).velocity_base_mps[static_cast<std::size_t>(index(joint))].norm());
  }
  return v;
}

// Two people, each from beyond one end of the path to just past it, the ends opposite; one
// faster than v_H_danger, the other slower.
AssertionResult opposite_sides_holds(const Config& config, const sim::Scenario& s) {
  if (s.scripted_humans.size() < 2) return AssertionFailure() << "fewer than two people";
  const sim::PathFootprint path = sim::path_footprint(config);
  const auto side = [&](const Eigen::Vector2d& p) { return (p - path.centre).dot(path.axis); };
  const auto& a = s.scripted_humans[0].spec();
  const auto& b = s.scripted_humans[1].spec();
  for (const auto* h : {&a, &b}) {
    if (side(h->start_base_m) * side(h->waypoints[0].to_base_m) <= 0.0)
      return AssertionFailure() << "a person crosses the path's middle";
    if (std::abs(side(h->waypoints[0].to_base_m)) <= path.half_length_m)
      return AssertionFailure() << "a person does not stop beyond the path's end";
  }
  if (side(a.start_base_m) * side(b.start_base_m) >= 0.0)
    return AssertionFailure() << "both on one side";
  const double v = config.safety.v_h_danger_mps;
  const double va = a.waypoints[0].speed_mps, vb = b.waypoints[0].speed_mps;
  if (!(std::max(va, vb) > v && std::min(va, vb) < v))
    return AssertionFailure() << "speeds " << va << ", " << vb << " not one fast, one slow";
  return AssertionSuccess();
}

// Standing still for 20 s within 0.35 m of the path (the torso over its edge), then gone or
// at least a metre away.
AssertionResult stand_on_path_holds(const Config& config, const sim::Scenario& s) {
  const sim::ScriptedHuman& h = s.scripted_humans[0];
  double still_from = -1.0, longest = 0.0;
  Eigen::Vector2d spot = Eigen::Vector2d::Zero();
  for (double t = 0.0; t < s.duration_s; t += 0.05) {
    const bool here = h.at(t).present && still_from >= 0.0 && (hip_at(h, t) - spot).norm() < 1e-6;
    if (!here) {
      if (still_from >= 0.0 && t - 0.05 - still_from > longest) {
        longest = t - 0.05 - still_from;
        if (longest >= sim::kStandOnPathS - 0.1) break;
      }
      still_from = h.at(t).present ? t : -1.0;
      if (still_from >= 0.0) spot = hip_at(h, t);
    }
  }
  if (longest < sim::kStandOnPathS - 0.1) return AssertionFailure() << "stood " << longest << " s";
  if (sim::floor_distance_to_path(config, spot) > 0.35)
    return AssertionFailure() << "stood " << sim::floor_distance_to_path(config, spot) << " m off";
  const double end = s.duration_s - 1e-3;
  if (h.at(end).present && (hip_at(h, end) - spot).norm() < 1.0)
    return AssertionFailure() << "has not left at the end";
  return AssertionSuccess();
}

// Beside the path; every reach aims at a point of the path with a 1-2 m/s hand.
AssertionResult reach_at_tool_holds(const Config& config, const sim::Scenario& s) {
  const sim::ScriptedHuman& h = s.scripted_humans[0];
  if (h.spec().reaches.empty()) return AssertionFailure() << "no reach";
  for (const sim::HumanReach& r : h.spec().reaches) {
    if (sim::floor_distance_to_path(config, r.target_base_m.head<2>()) > 1e-9)
      return AssertionFailure() << "a reach aims off the path";
    if (sim::floor_distance_to_path(config, hip_at(h, r.start_s)) > 0.6)
      return AssertionFailure() << "reaches from more than 0.6 m off the path";
    const Joint wrist = r.right_arm ? Joint::kRightWrist : Joint::kLeftWrist;
    const double v = peak_speed(h, wrist, r.start_s, r.start_s + r.duration_s);
    if (v < 0.99 * sim::kReachHandMinMps || v > 1.01 * sim::kReachHandMaxMps)
      return AssertionFailure() << "hand at " << v << " m/s";
  }
  return AssertionSuccess();
}

// From entering to arriving: the hips at 1.5 m/s, straight at the base.
AssertionResult walk_at_base_holds(const Config&, const sim::Scenario& s) {
  const sim::ScriptedHuman& h = s.scripted_humans[0];
  const auto& spec = h.spec();
  const double arrive = spec.enter_s + (spec.waypoints[0].to_base_m - spec.start_base_m).norm() /
                                           spec.waypoints[0].speed_mps;
  for (double t = spec.enter_s + 0.01; t < arrive - 0.01; t += 0.05) {
    const Eigen::Vector2d v =
        h.at(t).velocity_base_mps[static_cast<std::size_t>(index(Joint::kHipCenter))].head<2>();
    const Eigen::Vector2d to_base = -hip_at(h, t).normalized();
    if (std::abs(v.norm() - sim::kBaseWalkerSpeedMps) > 1e-3)
      return AssertionFailure() << "hips at " << v.norm() << " m/s";
    if (v.normalized().dot(to_base) < std::cos(0.5 * M_PI / 180.0))
      return AssertionFailure() << "not straight at the base";
  }
  return arrive - spec.enter_s > 1.0 ? AssertionSuccess()
                                     : AssertionFailure() << "a walk under a second";
}

// Every leg at v_H_danger +- 10 %, the rules' threshold as the config gives it.
AssertionResult hover_holds(const Config& config, const sim::Scenario& s) {
  const double v = config.safety.v_h_danger_mps;
  const auto& legs = s.scripted_humans[0].spec().waypoints;
  if (legs.size() < 4) return AssertionFailure() << legs.size() << " legs";
  // By the path, never nearer the base than the path is: not through the robot's base.
  const double clearance = sim::floor_distance_to_path(config, Eigen::Vector2d::Zero());
  const sim::ScriptedHuman& h = s.scripted_humans[0];
  for (double t = h.spec().enter_s; t < s.duration_s; t += 0.05) {
    if (hip_at(h, t).norm() < clearance - 1e-9)
      return AssertionFailure() << "at " << hip_at(h, t).norm() << " m from the base";
  }
  for (const sim::HumanWaypoint& w : legs) {
    if (std::abs(w.speed_mps - v) > sim::kHoverBand * v + 1e-12)
      return AssertionFailure() << "a leg at " << w.speed_mps << " m/s";
  }
  return AssertionSuccess();
}

// Present at t = 0 with every joint but the head in the Kinect's view.
AssertionResult in_view_holds(const Config& config, const sim::Scenario& s) {
  const sim::HumanTruth truth = s.scripted_humans[0].at(0.0);
  if (!truth.present) return AssertionFailure() << "not there at t = 0";
  const double clearance = sim::floor_distance_to_path(config, Eigen::Vector2d::Zero());
  if (hip_at(s.scripted_humans[0], 0.0).norm() < clearance - 1e-9)
    return AssertionFailure() << "starts inside the robot";
  const int seen = sim::joints_in_view(config, truth);
  return seen >= kJointCount - 1 ? AssertionSuccess()
                                 : AssertionFailure() << seen << " joints in view";
}

AssertionResult fault_holds(const Config&, const sim::Scenario& s) {
  return s.faults.size() == 1 ? AssertionSuccess() : AssertionFailure() << "no fault";
}

AssertionResult holds(const Config& config, const sim::Scenario& s) {
  if (s.situation == "opposite_sides") return opposite_sides_holds(config, s);
  if (s.situation == "stand_on_path") return stand_on_path_holds(config, s);
  if (s.situation == "reach_at_tool") return reach_at_tool_holds(config, s);
  if (s.situation == "walk_at_base") return walk_at_base_holds(config, s);
  if (s.situation == "hover_at_danger") return hover_holds(config, s);
  if (s.situation == "in_view_at_start") return in_view_holds(config, s);
  if (s.situation == "fault") return fault_holds(config, s);
  if (s.situation == "random_approach") return AssertionSuccess();
  return AssertionFailure() << "unknown situation '" << s.situation << "'";
}

TEST(Situations, AModestSuiteHoldsEverySituationAndEveryFaultKind) {
  const Config config = sim_config();
  std::map<std::string, int> situations;
  std::set<std::string> faults;
  std::set<int> people;
  constexpr int kBlock = sim::kSituationCount;
  for (int k = 0; k < kBlock * 14; ++k) {
    const sim::Scenario s = sim::random_scenario(config, 1, k);
    ++situations[s.situation];
    for (const sim::FaultSpec& f : s.faults) faults.insert(sim::to_string(f.kind));
    EXPECT_EQ(s.faults.empty(), s.situation != "fault") << s.name;
    people.insert(static_cast<int>(s.scripted_humans.size()));
    // Every block of kBlock runs holds each situation once.
    if (k % kBlock == kBlock - 1) {
      for (const auto& [name, n] : situations) EXPECT_EQ(n, k / kBlock + 1) << name;
    }
  }
  EXPECT_EQ(situations.size(), static_cast<std::size_t>(kBlock));
  EXPECT_EQ(faults.size(), 14u);  // every FaultKind
  EXPECT_EQ(people, (std::set<int>{1, 2, 3}));
}

TEST(Situations, WithoutFaultsTheBlocksLeaveTheFaultOut) {
  const Config config = sim_config();
  sim::SuiteOptions options;
  options.faults = false;
  for (int k = 0; k < 3 * (sim::kSituationCount - 1); ++k) {
    const sim::Scenario s = sim::random_scenario(config, 4, k, options);
    EXPECT_TRUE(s.faults.empty());
    EXPECT_NE(s.situation, "fault");
  }
}

TEST(Situations, ShardsGetEverySituation) {
  // Shard 1/8 takes k = 0, 8, 16, ...: a shuffle per block gives it a mix, not one situation.
  const Config config = sim_config();
  std::set<std::string> seen;
  for (int k = 0; k < 200; k += 8) seen.insert(sim::random_scenario(config, 1, k).situation);
  EXPECT_GE(seen.size(), 6u);
}

class SituationClaim : public ::testing::TestWithParam<Situation> {};

TEST_P(SituationClaim, HoldsInEveryDraw) {
  const Config config = sim_config();
  sim::SuiteOptions options;
  options.only = GetParam();
  for (int k = 0; k < 12; ++k) {
    const sim::Scenario s = sim::random_scenario(config, 3, k, options);
    ASSERT_EQ(s.situation, sim::to_string(GetParam()));
    EXPECT_TRUE(holds(config, s)) << s.name;
    EXPECT_GE(s.scripted_humans.size(), 1u);
    EXPECT_LE(s.scripted_humans.size(), static_cast<std::size_t>(sim::kMaxSuitePeople));
  }
}

TEST_P(SituationClaim, HoldsInItsScenarioFile) {
  const std::string path =
      test::source_dir() + "/scenarios/situation_" + sim::to_string(GetParam()) + ".toml";
  const sim::ScenarioLoad load = sim::load_scenario(path);
  ASSERT_TRUE(load.ok) << load.error;
  EXPECT_EQ(load.scenario.situation, sim::to_string(GetParam()));
  EXPECT_TRUE(holds(sim_config(), load.scenario));
}

INSTANTIATE_TEST_SUITE_P(All, SituationClaim,
                         ::testing::Values(Situation::kRandomApproach, Situation::kOppositeSides,
                                           Situation::kStandOnPath, Situation::kReachAtTool,
                                           Situation::kWalkAtBase, Situation::kHoverAtDanger,
                                           Situation::kInViewAtStart, Situation::kFault),
                         [](const auto& info) { return std::string(sim::to_string(info.param)); });

TEST(Situations, TheHoverFollowsTheConfigsDangerSpeed) {
  Config config = sim_config();
  config.safety.v_h_danger_mps = 0.35;  // not the paper's 0.2: the band must move with it
  sim::SuiteOptions options;
  options.only = Situation::kHoverAtDanger;
  const sim::Scenario s = sim::random_scenario(config, 2, 0, options);
  EXPECT_TRUE(hover_holds(config, s));
  EXPECT_FALSE(hover_holds(sim_config(), s));
}

TEST(Situations, AScenarioFileReadsBackToTheSameScripts) {
  const Config config = sim_config();
  for (int k = 0; k < 2 * sim::kSituationCount; ++k) {
    const sim::Scenario s = sim::random_scenario(config, 5, k);
    const sim::ScenarioLoad back = sim::load_scenario_text(
        sim::scenario_toml(s, "../config/sim.toml"), test::source_dir() + "/scenarios/x.toml");
    ASSERT_TRUE(back.ok) << back.error;
    EXPECT_EQ(back.scenario.situation, s.situation);
    EXPECT_EQ(back.scenario.duration_s, s.duration_s);
    EXPECT_EQ(back.scenario.seed, s.seed);
    ASSERT_EQ(back.scenario.faults.size(), s.faults.size());
    for (std::size_t i = 0; i < s.faults.size(); ++i) {
      EXPECT_EQ(back.scenario.faults[i].kind, s.faults[i].kind);
      EXPECT_EQ(back.scenario.faults[i].start_s, s.faults[i].start_s);
      EXPECT_EQ(back.scenario.faults[i].target, s.faults[i].target);
    }
    ASSERT_EQ(back.scenario.scripted_humans.size(), s.scripted_humans.size());
    for (std::size_t p = 0; p < s.scripted_humans.size(); ++p) {
      for (double t = 0.0; t < s.duration_s; t += 0.37) {
        const sim::HumanTruth a = back.scenario.scripted_humans[p].at(t);
        const sim::HumanTruth b = s.scripted_humans[p].at(t);
        ASSERT_EQ(a.present, b.present) << s.name << " person " << p << " t " << t;
        if (!a.present) continue;
        for (std::size_t j = 0; j < a.joint_base_m.size(); ++j) {
          EXPECT_EQ(a.joint_base_m[j], b.joint_base_m[j])
              << s.name << " person " << p << " t " << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace aca
