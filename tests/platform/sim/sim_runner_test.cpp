#include "platform/sim/sim_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "firmware/safety/untracked_person.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/sim_world.hpp"
#include "tests/platform/sim/sim_test_inputs.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca {
namespace {

using test::scenario_from;
using test::sim_config;

TEST(SimRunner, SameSeedGivesIdenticalTelemetry) {
  const Config config = sim_config();
  const sim::Scenario scenario =
      test::source_dir().empty()
          ? sim::Scenario{}
          : sim::load_scenario(test::source_dir() + "/scenarios/paper.toml").scenario;
  const sim::SimRun a = sim::run_scenario(config, scenario, {});
  const sim::SimRun b = sim::run_scenario(config, scenario, {});
  ASSERT_TRUE(a.ok && b.ok) << a.error << b.error;
  EXPECT_EQ(a.report.telemetry_hash, b.report.telemetry_hash);
  EXPECT_NE(a.report.telemetry_hash, kHashSeed);
  EXPECT_EQ(a.report.cycles, static_cast<std::uint64_t>(scenario.duration_s / 0.004));
}

TEST(SimRunner, DifferentSeedGivesDifferentTelemetry) {
  const Config config = sim_config();
  sim::Scenario scenario =
      sim::load_scenario(test::source_dir() + "/scenarios/paper.toml").scenario;
  const auto a = sim::run_scenario(config, scenario, {}).report.telemetry_hash;
  scenario.seed += 1;  // another noise stream of the skeleton sensor
  EXPECT_NE(a, sim::run_scenario(config, scenario, {}).report.telemetry_hash);
}

TEST(SimRunner, ArmFollowsTheWorkingPathAndTheHumanIsTracked) {
  const sim::Scenario scenario =
      sim::load_scenario(test::source_dir() + "/scenarios/paper.toml").scenario;
  const sim::SimRun run = sim::run_scenario(sim_config(), scenario, {});
  ASSERT_TRUE(run.ok);
  EXPECT_GE(run.report.path_cycles, 1.0);
  EXPECT_GT(run.report.measurements, 600u);          // 30 Hz over 24 s
  EXPECT_GT(run.report.avoidance_number, 0);         // the person comes close enough to be avoided
  EXPECT_GE(run.report.true_min_separation_m, 0.2);  // and never within D_HR_min
  EXPECT_EQ(run.report.heap_allocations_in_loop, 0u);
}

TEST(SimRunner, DifferentScenarioGivesDifferentTelemetry) {
  const Config config = sim_config();
  const auto quiet = scenario_from("quiet.toml", "duration_s = 4.0\n");
  const auto dropout = scenario_from("dropout.toml",
                                     "duration_s = 4.0\n[[fault]]\nkind = \"sensor_dropout\"\n"
                                     "start_s = 1.0\n");
  EXPECT_NE(sim::run_scenario(config, quiet, {}).report.telemetry_hash,
            sim::run_scenario(config, dropout, {}).report.telemetry_hash);
}

TEST(SimRunner, ThroughputOfAnEmptyCellIsOne) {
  const sim::SimRun run =
      sim::run_scenario(sim_config(), scenario_from("empty.toml", "duration_s = 6.0\n"), {});
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_GT(run.report.path_progress_m, 0.5);
  EXPECT_EQ(run.report.empty_cell_progress_m, run.report.path_progress_m);
  EXPECT_EQ(run.report.throughput_ratio, 1.0);
  EXPECT_EQ(run.report.mode_changes, 0);
}

// The empty-cell reference inside run_scenario is the scenario without its people run alone,
// and it changes nothing of the run it is the reference of (figures, telemetry hash).
TEST(SimRunner, EmptyCellReferenceIsTheRunWithoutPeopleAndLeavesTheRunAlone) {
  const Config config = sim_config();
  const sim::Scenario scenario =
      sim::load_scenario(test::source_dir() + "/scenarios/paper.toml").scenario;
  sim::SimOutputs no_reference;
  no_reference.empty_cell_reference = false;
  const sim::SimRun run = sim::run_scenario(config, scenario, {});
  const sim::SimRun alone = sim::run_scenario(config, scenario, no_reference);
  sim::Scenario empty = scenario;
  empty.scripted_humans.clear();
  const sim::SimRun reference = sim::run_scenario(config, empty, no_reference);
  ASSERT_TRUE(run.ok && alone.ok && reference.ok) << run.error << alone.error << reference.error;
  EXPECT_EQ(run.report.telemetry_hash, alone.report.telemetry_hash);
  EXPECT_EQ(run.report.path_progress_m, alone.report.path_progress_m);
  EXPECT_EQ(run.report.avoidance_number, alone.report.avoidance_number);
  EXPECT_EQ(alone.report.throughput_ratio, report::RunReport::kNoThroughput);
  EXPECT_EQ(run.report.empty_cell_progress_m, reference.report.path_progress_m);
  EXPECT_GT(run.report.throughput_ratio, 0.0);
  EXPECT_LT(run.report.throughput_ratio, 1.0);  // the person costs production
  EXPECT_EQ(run.report.throughput_ratio,
            run.report.path_progress_m / reference.report.path_progress_m);
  EXPECT_GT(run.report.mode_changes, 0);
  EXPECT_DOUBLE_EQ(run.report.mode_changes_per_min,
                   run.report.mode_changes / (run.report.sim_time_s / 60.0));
}

TEST(SimRunner, RunsFarFasterThanRealTime) {
#if defined(ACA_SANITIZE)
  GTEST_SKIP() << "timing is not meaningful under AddressSanitizer";
#endif
  const Config config = sim_config();
  const sim::SimRun run =
      sim::run_scenario(config, scenario_from("fast.toml", "duration_s = 60.0\n"), {});
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.report.cycles, 15000u);
  EXPECT_LT(run.report.wall_time_s, 30.0);  // sanity bound only; the figure is in the report
  EXPECT_GT(run.report.realtime_factor, 2.0);
}

TEST(SimRunner, NoHeapAllocationOverHundredThousandCycles) {
  const Config config = sim_config();
  const sim::SimRun run =
      sim::run_scenario(config, scenario_from("long.toml", "duration_s = 400.0\n"), {});
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_GE(run.report.cycles, 100000u);
  EXPECT_EQ(run.report.heap_allocations_in_loop, 0u);
}

TEST(SimRunner, MeasuresTheControlStackHighWaterMark) {
  const Config config = sim_config();
  const sim::SimRun run =
      sim::run_scenario(config, scenario_from("s.toml", "duration_s = 1.0\n"), {});
  ASSERT_TRUE(run.ok);
  EXPECT_EQ(run.report.stack_size_bytes, config.rt.stack_bytes);
  EXPECT_GT(run.report.stack_high_water_bytes, 1000u);
  EXPECT_LT(run.report.stack_high_water_bytes, run.report.stack_size_bytes);
}

// A silent sensor and one stuck on its last measurement (new sequence numbers, the old capture
// time) are the same to the loop: no new measurement, SAFE_STOP at the stall timeout.
class SkeletonStall : public ::testing::TestWithParam<const char*> {};

TEST_P(SkeletonStall, StopsTheArmAfterTheStallTimeout) {
  Config config = sim_config();
  const auto scenario =
      scenario_from("stall.toml", std::string("duration_s = 5.0\n[[fault]]\nkind = \"") +
                                      GetParam() + "\"\nstart_s = 2.0\n");
  const sim::SimRun run = sim::run_scenario(config, scenario, {});
  ASSERT_TRUE(run.ok);
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "camera_stalled");
  ASSERT_GE(run.report.transitions.size(), 3u);
  const SupervisorTransition& stop = run.report.transitions[2];
  EXPECT_EQ(stop.reason, SupervisorEvent::kCameraStalled);
  // Last frame before the dropout captured at ~1.967 s; stalled once the newest view of the
  // cell is more than 0.5 s old (whatever the sensor's latency: the timer runs on capture time).
  EXPECT_NEAR(to_seconds(stop.time), 2.0 + config.camera.stall_timeout_s, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Faults, SkeletonStall,
                         ::testing::Values("sensor_dropout", "frozen_frames"));

// Two people: the sensor tracks the one it took first, like the SDK's track ids, even when the
// other comes nearer the robot; the other is the measurement's untracked second skeleton.
TEST(SimWorld, TheTrackedPersonSticksAndTheOtherIsReportedUntracked) {
  const Config config = sim_config();
  const auto scenario = scenario_from("two.toml", R"(duration_s = 4.0
[[human]]
kind = "scripted"
start_base_m = [0.3, -1.0]
  [[human.waypoint]]
  to_base_m = [0.3, -1.0]
  speed_mps = 0.1
  pause_s = 10.0
[[human]]
kind = "scripted"
start_base_m = [-0.5, -1.6]
enter_s = 0.5
  [[human.waypoint]]
  to_base_m = [0.5, -0.5]
  speed_mps = 0.5
)");
  static sim::SimWorld world;  // megabytes (the depth camera's buffers): never on the stack
  world.boot(config, scenario, 0, JointVector::Zero());
  const auto hip_distance = [&](int i) {
    return world.human(i)
        .joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))]
        .head<2>()
        .norm();
  };
  bool second_came_nearer = false;
  for (TimeNs t = 0; t <= 3 * kNsPerS; t += 4 * kNsPerMs) {
    world.step_to(t);
    ASSERT_EQ(world.observed_human(), 0) << to_seconds(t);
    second_came_nearer |= world.human(1).present && hip_distance(1) < hip_distance(0);
  }
  EXPECT_TRUE(second_came_nearer);
  SkeletonMeasurement m;
  ASSERT_TRUE(world.skeleton_sensor().latest(m));
  EXPECT_TRUE(m.person_detected);
  EXPECT_TRUE(m.other_detected);
}

// Three people: the third is neither skeleton, so he comes as a position-only player, and the
// loop hands the guard a point of his (a body-sized cylinder around his position): the one
// untracked person (the second skeleton is the second track's, issue 16 part 2). Before issue 14
// he did not exist for the controller.
class UntrackedProbe final : public sim::CycleObserver {
 public:
  void after_cycle(std::uint64_t, TimeNs, bool loop_ran, const ControlLoop& loop,
                   const sim::SimWorld& world) override {
    if (!loop_ran) return;
    const UntrackedPoints& points = loop.last_cycle().untracked.points;
    max_points = std::max(max_points, points.size());
    if (world.human_count() < 3 || !world.human(2).present) return;
    const Eigen::Vector3d hips =
        world.human(2).joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))];
    for (const UntrackedPoint& u : points) {
      // His cylinder's surface: within its radius (and the noise) of his vertical axis.
      if ((u.p_base_m - hips).head<2>().norm() < kPositionOnlyRadiusM + 0.05) ++third_seen;
    }
  }
  int max_points = 0;
  int third_seen = 0;
};

// Three people standing in view, each farther from the base than the one before: the first two
// are the two tracks, the third a position-only player (an untracked point).
TEST(SimWorld, AThirdPersonIsAPositionOnlyPlayerTheGuardKeepsAwayFrom) {
  const Config config = sim_config();
  const auto standing = [](const char* at) {
    return std::string("[[human]]\nkind = \"scripted\"\nstart_base_m = ") + at +
           "\n  [[human.waypoint]]\n  to_base_m = " + at +
           "\n  speed_mps = 0.1\n  pause_s = 10.0\n";
  };
  const std::string people =
      std::string("duration_s = 3.0\n") + standing("[0.3, -1.0]") + standing("[-1.0, 0.7]");
  const std::string third = standing("[-0.4, -1.3]");
  const auto scenario = scenario_from("three_sensor.toml", people + third);
  static sim::SimWorld world;  // megabytes (the depth camera's buffers): never on the stack
  world.boot(config, scenario, 0, JointVector::Zero());
  for (TimeNs t = 0; t <= kNsPerS; t += 4 * kNsPerMs) world.step_to(t);
  SkeletonMeasurement m;
  ASSERT_TRUE(world.skeleton_sensor().latest(m));
  EXPECT_EQ(world.observed_human(), 0);
  EXPECT_TRUE(m.person_detected);
  EXPECT_TRUE(m.other_detected);
  ASSERT_EQ(m.position_only_count, 1);
  UntrackedProbe probe;
  sim::SimOutputs out;
  out.observer = &probe;
  out.empty_cell_reference = false;
  ASSERT_TRUE(sim::run_scenario(config, scenario, out).ok);
  EXPECT_EQ(probe.max_points, 1);
  EXPECT_GT(probe.third_seen, 100);
  UntrackedProbe two;
  out.observer = &two;
  ASSERT_TRUE(sim::run_scenario(config, scenario_from("two_still.toml", people), out).ok);
  EXPECT_EQ(two.max_points, 0);  // both tracked: nobody untracked
  EXPECT_EQ(two.third_seen, 0);
}

// --- Two tracks in the loop (issue 16 part 2) ---------------------------------------------------

// Per cycle: whether each of the loop's two trackers follows its own person (hip centre within
// 0.3 m of that person's truth) or the other one.
class TwoTrackProbe final : public sim::CycleObserver {
 public:
  void after_cycle(std::uint64_t, TimeNs, bool loop_ran, const ControlLoop& loop,
                   const sim::SimWorld& world) override {
    if (!loop_ran) return;
    const auto hips = static_cast<std::size_t>(index(Joint::kHipCenter));
    for (int k = 0; k < 2; ++k) {
      const HumanEstimate* h = loop.tracked_human(k);
      if (h == nullptr) continue;
      const auto off = [&](int person) {
        const sim::HumanTruth& t = world.human(person);
        return t.present ? (h->joint_base_m[hips] - t.joint_base_m[hips]).head<2>().norm() : 1e9;
      };
      int& own = person_[static_cast<std::size_t>(k)];
      if (own < 0) own = off(0) < off(1) ? 0 : 1;  // whom the track took first
      ++tracked[static_cast<std::size_t>(k)];
      if (off(own) < 0.3) ++on_own[static_cast<std::size_t>(k)];
      if (off(1 - own) < 0.3 && off(1 - own) < off(own)) ++on_other[static_cast<std::size_t>(k)];
    }
    max_points = std::max(max_points, loop.last_cycle().untracked.points.size());
  }
  std::array<int, 2> person_ = {-1, -1};
  std::array<int, 2> tracked{}, on_own{}, on_other{};
  int max_points = 0;
};

// Two people walk across each other in front of the camera (the skeleton sensor's two skeletons,
// under their track ids): each of the loop's trackers stays on the person it took first, all the
// way (never nearer the other), and nobody is an untracked point.
TEST(SimWorld, TwoPeopleCrossingKeepTheirTracksInTheLoop) {
  const Config config = sim_config();
  const auto scenario = scenario_from("crossing.toml", R"(duration_s = 5.0
[[human]]
kind = "scripted"
start_base_m = [0.8, -1.2]
  [[human.waypoint]]
  to_base_m = [-0.8, -1.2]
  speed_mps = 0.6
  pause_s = 10.0
[[human]]
kind = "scripted"
start_base_m = [-0.8, -1.0]
  [[human.waypoint]]
  to_base_m = [0.8, -1.0]
  speed_mps = 0.6
  pause_s = 10.0
)");
  TwoTrackProbe probe;
  sim::SimOutputs out;
  out.observer = &probe;
  out.empty_cell_reference = false;
  ASSERT_TRUE(sim::run_scenario(config, scenario, out).ok);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(probe.tracked[k], 1000) << k;  // of 1250 cycles
    EXPECT_EQ(probe.on_other[k], 0) << k;
    EXPECT_GT(probe.on_own[k], probe.tracked[k] * 9 / 10) << k;
  }
  EXPECT_NE(probe.person_[0], probe.person_[1]);
  EXPECT_EQ(probe.max_points, 0);
}

TEST(SimRunner, NormalEndIsACommandedStop) {
  const sim::SimRun run =
      sim::run_scenario(sim_config(), scenario_from("end.toml", "duration_s = 2.0\n"), {});
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "stop_commanded");
}

TEST(SimRunner, WritesTelemetryCsvWithOneRowPerCycle) {
  const std::string csv = test::write_temp_file("t.csv", "");
  sim::SimOutputs out;
  out.telemetry_csv = csv;
  const sim::SimRun run =
      sim::run_scenario(sim_config(), scenario_from("csv.toml", "duration_s = 1.0\n"), out);
  ASSERT_TRUE(run.ok);
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("cycle,t_s,state", 0), 0u);
  int rows = 0;
  const auto columns = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
  while (std::getline(in, line)) {
    ++rows;
    ASSERT_EQ(columns(line), columns(header)) << "row " << rows << ": " << line;
  }
  EXPECT_EQ(rows, 250);
}

}  // namespace
}  // namespace aca
