// A person who stands still on the working path for 20 s (issue 14: 33 avoidance actions in
// 22.8 s before the rule table's re-entry dwell): at most one change of the rule table's action
// per 5 s of his standing, on both camera inputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "platform/sim/sim_runner.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"
#include "tests/platform/sim/sim_test_inputs.hpp"

namespace aca {
namespace {

// scenarios/stand_on_path.toml: he walks up, arrives on the path at about 5.1 s, stands 20 s and
// turns to leave at about 25.1 s.
constexpr double kStandFromS = 5.0;
constexpr double kStandToS = 25.0;

sim::Scenario standing_person(sim::SimCamera camera) {
  sim::Scenario s =
      sim::load_scenario(test::source_dir() + "/scenarios/stand_on_path.toml").scenario;
  s.sensor.camera = camera;
  return s;
}

// The times at which the action column of a telemetry CSV changes.
std::vector<double> action_changes(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header: cycle,t_s,state,action,...
  std::vector<double> at;
  std::string previous;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string cycle, t, state, action;
    std::getline(fields, cycle, ',');
    std::getline(fields, t, ',');
    std::getline(fields, state, ',');
    std::getline(fields, action, ',');
    if (!previous.empty() && action != previous) at.push_back(std::stod(t));
    previous = action;
  }
  return at;
}

void expect_no_chattering(sim::SimCamera camera, const char* name) {
  sim::SimOutputs outputs;
  outputs.telemetry_csv = test::write_temp_file(std::string("stand_") + name + ".csv", "");
  outputs.empty_cell_reference = false;  // not needed here
  const sim::SimRun run = sim::run_scenario(test::sim_config(), standing_person(camera), outputs);
  ASSERT_TRUE(run.ok) << run.error;
  const std::vector<double> changes = action_changes(outputs.telemetry_csv);
  EXPECT_EQ(static_cast<std::int64_t>(changes.size()), run.report.mode_changes);
  int while_standing = 0;
  std::string listing;
  for (double t : changes) {
    listing += " " + std::to_string(t);
    if (t >= kStandFromS && t <= kStandToS) ++while_standing;
  }
  EXPECT_GE(changes.size(), 1u) << name << ": he is in the way, the arm must react";
  EXPECT_LE(while_standing, (kStandToS - kStandFromS) / 5.0) << name << ":" << listing;
  EXPECT_EQ(run.report.robot_caused_violations, 0) << name;
  EXPECT_EQ(run.report.heap_allocations_in_loop, 0u) << name;
}

TEST(StandingPerson, AtMostOneActionChangePerFiveSecondsOnTheSkeletonSensor) {
  expect_no_chattering(sim::SimCamera::kSkeleton, "skeleton");
}

TEST(StandingPerson, AtMostOneActionChangePerFiveSecondsOnTheDepthPath) {
  expect_no_chattering(sim::SimCamera::kDepth, "depth");
}

}  // namespace
}  // namespace aca
