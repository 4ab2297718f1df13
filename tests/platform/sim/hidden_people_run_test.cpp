// Depth suite runs in which a person near the arm dropped out of perception's output (issue
// 14): in run 9 a third person at the arm was hidden behind the person standing between him and
// the Kinect, the guard saw nobody there and let the arm move into him (82 robot-caused cycles
// under D_HR_min); runs 53 and 178 had 13 and 43 the same way. Perception now holds such a
// person where he was last seen (firmware/perception/hidden_people.hpp). The runs are the seed-1
// suite's, written with `aca sim --suite 200 --seed 1 --only K --write-scenario`.
#include <gtest/gtest.h>

#include <string>

#include "platform/sim/sim_runner.hpp"
#include "tests/platform/sim/sim_test_inputs.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

sim::SimRun run_depth(int suite_run) {
  sim::ScenarioLoad load = sim::load_scenario(test::source_dir() + "/tests/data/suite_hidden/run_" +
                                              std::to_string(suite_run) + ".toml");
  EXPECT_TRUE(load.ok) << load.error;
  load.scenario.sensor.camera = sim::SimCamera::kDepth;
  sim::SimOutputs outputs;
  outputs.empty_cell_reference = false;
  return sim::run_scenario(test::sim_config(), load.scenario, outputs);
}

TEST(HiddenPeopleRun, APersonHiddenAtTheArmIsNeverMovedInto) {
  for (const int k : {9, 53, 178}) {
    const sim::SimRun run = run_depth(k);
    ASSERT_TRUE(run.ok) << run.error;
    EXPECT_EQ(run.report.robot_caused_violations, 0) << "suite run " << k;
    EXPECT_GT(run.report.human_caused_violations, 0) << "suite run " << k << ": he walked in";
    EXPECT_EQ(run.report.heap_allocations_in_loop, 0u) << "suite run " << k;
  }
}

}  // namespace
}  // namespace aca
