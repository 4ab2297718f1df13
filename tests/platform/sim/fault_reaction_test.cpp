// Issue 3's reactions, end to end in the simulated cell: each injected drive-side fault brings
// every drive to quick stop within one cycle of its detection, and shows in the report.
#include <gtest/gtest.h>

#include "platform/config/config_loader.hpp"
#include "platform/sim/sim_runner.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca {
namespace {

sim::SimRun run_with(const std::string& name, const std::string& faults) {
  const auto config = config::load_config(test::source_dir() + "/config/sim.toml");
  EXPECT_TRUE(config.config.has_value());
  const sim::ScenarioLoad s =
      sim::load_scenario(test::write_temp_file(name, "duration_s = 4.0\n" + faults));
  EXPECT_TRUE(s.ok) << s.error;
  return sim::run_scenario(*config.config, s.scenario, {});
}

TEST(DrivesInTheCell, BootEnablesAllSixWithinASecondAndFollowsThePath) {
  const sim::SimRun run = run_with("clean.toml", "");
  ASSERT_TRUE(run.ok);
  EXPECT_GT(run.report.drives_enabled_s, 0.0);
  EXPECT_LT(run.report.drives_enabled_s, 1.0);
  EXPECT_LT(run.report.ee_path_error_max_mm, 1.0);  // measured arm vs the path
  EXPECT_TRUE(run.report.faults.empty());
  EXPECT_EQ(run.report.heap_allocations_in_loop, 0u);
}

struct FaultCase {
  const char* kind;
  const char* stop_reason;
  const char* drive_fault;
};

class InjectedFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(InjectedFault, QuickStopsWithinOneCycleAndReportsIt) {
  const FaultCase c = GetParam();
  const sim::SimRun run =
      run_with(std::string(c.kind) + ".toml",
               std::string("[[fault]]\nkind = \"") + c.kind + "\"\nstart_s = 2.0\ntarget = 2\n");
  ASSERT_TRUE(run.ok);
  EXPECT_EQ(run.report.final_state, "FAULT") << c.kind;
  EXPECT_EQ(run.report.stop_reason, c.stop_reason) << c.kind;
  ASSERT_FALSE(run.report.faults.empty()) << c.kind;
  const auto& f = run.report.faults.front();
  EXPECT_EQ(f.kind, c.drive_fault);
  EXPECT_GE(f.t_s, 2.0);
  EXPECT_LT(f.t_s, 2.5);
  EXPECT_LE(f.reaction_cycles, 1);
  EXPECT_GE(f.reaction_cycles, 0);
}

INSTANTIATE_TEST_SUITE_P(Faults, InjectedFault,
                         ::testing::Values(FaultCase{"drive_fault", "drive_fault", "drive_fault"},
                                           FaultCase{"heartbeat_loss", "heartbeat_lost",
                                                     "heartbeat_lost"},
                                           FaultCase{"bus_off", "bus_off", "bus_off"}));

TEST(DrivesInTheCell, ADriveThatNeverEnablesNeverStartsTheArm) {
  const sim::SimRun run =
      run_with("refuses.toml", "[[fault]]\nkind = \"drive_refuses_enable\"\nstart_s = 0.0\n");
  ASSERT_TRUE(run.ok);
  EXPECT_LT(run.report.drives_enabled_s, 0.0);  // null in the JSON
  EXPECT_EQ(run.report.final_state, "FAULT");
  EXPECT_EQ(run.report.path_cycles, 0.0);
  ASSERT_FALSE(run.report.faults.empty());
  EXPECT_EQ(run.report.faults.front().kind, "transition_timeout");
}

// A skeleton with a seen joint at NaN is input the estimator cannot use: SAFE_STOP
// invalid_input in the cycle that reads it (the UKF alone would just drop the joint and go on).
TEST(SensorInTheCell, NanJointStopsTheArmWithInvalidInput) {
  const std::string person =
      "[[human]]\nkind = \"scripted\"\nstart_base_m = [-0.45, -1.35]\nenter_s = 0.5\n";
  const sim::SimRun clean = run_with("person.toml", person);
  ASSERT_TRUE(clean.ok);
  EXPECT_EQ(clean.report.stop_reason,
            "stop_commanded");  // the scenario's end: the person alone is fine
  const sim::SimRun run =
      run_with("nan.toml", person + "[[fault]]\nkind = \"nan_joint\"\nstart_s = 2.0\ntarget = 8\n");
  ASSERT_TRUE(run.ok);
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "invalid_input");
  ASSERT_FALSE(run.report.transitions.empty());
  const SupervisorTransition& stop = run.report.transitions.back();
  EXPECT_GE(stop.time, from_seconds(2.0));
  EXPECT_LT(stop.time, from_seconds(2.5));  // the next frames, a latency later
}

TEST(DrivesInTheCell, FaultIsNotClearedWhenTheFaultGoesAway) {
  // The heartbeat comes back after 0.5 s: the controller stays in FAULT (recovery is explicit).
  const sim::SimRun run = run_with(
      "hb.toml", "[[fault]]\nkind = \"heartbeat_loss\"\nstart_s = 1.0\nduration_s = 0.5\n");
  EXPECT_EQ(run.report.final_state, "FAULT");
}

}  // namespace
}  // namespace aca
