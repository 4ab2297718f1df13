// The suite's situations (issue 14 part 3, platform/sim/scenario_suite.hpp): a modest suite holds
// every situation and every fault kind, and each situation's script does what it claims, in the
// suite's draws and in its scenario file (scenarios/situation_<situation>.toml), which is a suite
// run written by `aca sim --suite --only K --write-scenario`.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "firmware/safety/separation_guard.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "platform/sim/sim_runner.hpp"
#include "platform/sim/sim_skeleton_sensor.hpp"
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

// Walking in (docs/suites.md): over many draws, every situation, 1-3 people, several seeds, each
// person appears unseen or at the fence, far enough from the arm's path, and is first seen far
// enough from it; the in-view person stands outside the arm-at-rest separation at t = 0.
TEST(WalkIn, EveryPersonOfEveryDrawWalksIn) {
  const Config config = sim_config();
  const sim::WalkInRule rule = sim::walk_in_rule(config);
  std::set<std::string> situations;
  std::set<std::size_t> people;
  int checked = 0, seen = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u, 11u}) {
    for (int k = 0; k < 5 * sim::kSituationCount; ++k) {
      const sim::Scenario s = sim::random_scenario(config, seed, k);
      situations.insert(s.situation);
      people.insert(s.scripted_humans.size());
      for (std::size_t p = 0; p < s.scripted_humans.size(); ++p) {
        const bool in_view = s.situation == "in_view_at_start" && p == 0;
        const sim::WalkInCheck c =
            sim::check_walk_in(config, rule, s, static_cast<int>(p), in_view);
        EXPECT_TRUE(c.ok) << s.name << " (" << s.situation << ") person " << p << ": " << c.why;
        ++checked;
        seen += c.seen_s >= 0.0;
      }
    }
  }
  EXPECT_EQ(situations.size(), static_cast<std::size_t>(sim::kSituationCount));
  EXPECT_EQ(people, (std::set<std::size_t>{1, 2, 3}));
  EXPECT_GT(seen, checked / 2);  // most people are seen at all: the rule is no empty promise
}

// The rule can fail: runs 0 and 14 of seed 1 as the suite drew them before it (a random walker
// 0.27 m from the arm at his entry, a hover person 0.20 m), and run 182 (a person who walked in
// from the Kinect's own position, which blocks its view: camera_stalled on the depth path).
TEST(WalkIn, CatchesWhoAppearedByTheArmOrAtTheKinect) {
  const Config config = sim_config();
  const sim::WalkInRule rule = sim::walk_in_rule(config);
  struct Case {
    int run;
    int person;
    const char* why;
  };
  for (const Case& c : {Case{0, 0, "appears"}, Case{14, 0, "appears"}, Case{182, 0, "Kinect"}}) {
    const sim::ScenarioLoad load =
        sim::load_scenario(test::source_dir() + "/tests/data/suite_spawn/before_walk_in_" +
                           std::to_string(c.run) + ".toml");
    ASSERT_TRUE(load.ok) << load.error;
    const sim::WalkInCheck check = sim::check_walk_in(config, rule, load.scenario, c.person, false);
    EXPECT_FALSE(check.ok) << "run " << c.run;
    EXPECT_NE(check.why.find(c.why), std::string::npos) << "run " << c.run << ": " << check.why;
    if (c.run != 182) {
      EXPECT_LT(check.appear_m, 0.35) << "run " << c.run;
    }
  }
  // And a hand-made one: a person who appears in view 2 m in front of the base (inside the fence,
  // outside the arm's reach, seen at once).
  sim::Scenario s;
  s.duration_s = 5.0;
  sim::ScriptedHumanSpec h;
  h.start_base_m = Eigen::Vector2d(-1.0, -0.6);
  h.enter_s = 1.0;
  h.waypoints.push_back({Eigen::Vector2d(-0.9, -0.5), 0.5, 0.0});
  s.scripted_humans.emplace_back(h);
  const sim::WalkInCheck check = sim::check_walk_in(config, rule, s, 0, false);
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.why.find("in view inside the fence"), std::string::npos) << check.why;
}

// The entry distance is the reaction chain's, term by term (ISO/TS 15066 5.5.4.2 with the
// config's terms, ISO 13855's K, one frame of the sensor's sampling), not a picked number.
TEST(WalkIn, TheEntryDistanceIsTheReactionChains) {
  const Config config = sim_config();
  const sim::WalkInRule rule = sim::walk_in_rule(config);
  const SafetyConfig safety = safety_config(config);
  const SeparationConfig& sep = safety.separation;
  const double k = sep.human_speed_mps;
  EXPECT_EQ(k, 1.6);
  const double t_r = reaction_time_s(sep);
  const double frame = 1.0 / 30.0;
  const double v_r = rule.arm_speed_mps, t_s = rule.arm_stop_s;
  // The working path's cruise is 0.5 m/s at the flange; the fastest capsule end is about that.
  EXPECT_GT(v_r, 0.4);
  EXPECT_LT(v_r, config.safety.v_r_max_mps);
  EXPECT_GT(t_s, 0.0);
  const double fixed = sep.intrusion_c_m + sep.z_d_min_m + sep.z_r_m + config.safety.d_hr_min_m;
  EXPECT_NEAR(rule.entry_m, k * (t_r + t_s + frame) + v_r * t_r + v_r * t_s / 2.0 + fixed, 1e-9);
  EXPECT_NEAR(rule.at_start_m, k * (t_r + frame) + fixed, 1e-9);
  std::printf("entry %.3f m (v_r %.3f m/s, T_r %.3f s, T_s %.3f s), at start %.3f m\n",
              rule.entry_m, v_r, t_r, t_s, rule.at_start_m);
  // The arm's path: every pose's true arm, near the path's waypoints.
  ASSERT_FALSE(rule.arm.empty());
}

// The three safety-relay faults of the fault situation act under the suite's own config
// (config/sim.toml, unmodified): each stops the arm with its reason, in its suite run.
TEST(SuiteFaults, EveryRelayFaultStopsTheArmUnderTheSuitesConfig) {
  const Config config = sim_config();
  ASSERT_EQ(config.inputs.backend, InputBackend::kSim);
  struct Case {
    sim::FaultKind kind;
    const char* reason;
  };
  for (const Case& c : {Case{sim::FaultKind::kEstopPressed, "emergency_stop"},
                        Case{sim::FaultKind::kEnablingReleased, "enabling_released"},
                        Case{sim::FaultKind::kRelaySilent, "safety_input_lost"}}) {
    // The suite's first run with this fault (seed 1).
    int run = -1;
    for (int k = 0; k < 200 && run < 0; ++k) {
      const sim::Scenario s = sim::random_scenario(config, 1, k);
      if (!s.faults.empty() && s.faults[0].kind == c.kind) run = k;
    }
    ASSERT_GE(run, 0) << sim::to_string(c.kind);
    sim::Scenario s = sim::random_scenario(config, 1, run);
    s.faults[0].duration_s = 0.0;  // held to the end: the stop is the run's last word
    sim::SimOutputs outputs;
    outputs.empty_cell_reference = false;
    const sim::SimRun r = sim::run_scenario(config, s, outputs);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.report.stop_reason, c.reason) << sim::to_string(c.kind) << " run " << run;
    bool stopped = false;
    for (const SupervisorTransition& t : r.report.transitions) {
      stopped =
          stopped || (to_seconds(t.time) >= s.faults[0].start_s &&
                      (t.to == SupervisorState::kFault || t.to == SupervisorState::kSafeStop));
    }
    EXPECT_TRUE(stopped) << sim::to_string(c.kind) << " run " << run;
  }
}

}  // namespace
}  // namespace aca
