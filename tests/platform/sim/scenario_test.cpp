#include "platform/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/bad_input_cases.hpp"
#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

TEST(Scenario, PaperScenarioLoads) {
  const auto s = sim::load_scenario(test::source_dir() + "/scenarios/paper.toml");
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_GT(s.scenario.duration_s, 0.0);
}

// The recorded-people example replays real recordings from ../shared/data and keeps the person
// it tracks outside D_HR_min (none of them walks into the arm).
TEST(SimCommand, RecordedPeopleScenarioRuns) {
  const std::string report = test::binary_dir() + "/recorded_report.json";
  ASSERT_EQ(test::run_command(test::aca_binary() + " sim --scenario " + test::source_dir() +
                                  "/scenarios/recorded.toml --report " + report,
                              nullptr),
            0);
  std::ifstream in(report);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"heap_allocations_in_loop\": 0"), std::string::npos);
  EXPECT_NE(json.find("\"robot_caused_violations\": 0"), std::string::npos) << json;
  EXPECT_EQ(json.find("\"measurements\": 0,"), std::string::npos) << "nobody was tracked";
}

TEST(Scenario, RejectsEachMalformedExampleAtTheRightLine) {
  const auto cases = test::bad_input_cases("bad_scenarios");
  ASSERT_GE(cases.size(), 6u);
  for (const auto& c : cases) {
    const auto s = sim::load_scenario(c.path);
    EXPECT_FALSE(s.ok) << c.path;
    EXPECT_EQ(s.error.rfind(c.expected_prefix, 0), 0u)
        << "got: " << s.error << "\nwant prefix: " << c.expected_prefix;
    EXPECT_NE(s.error.find(c.expected_text), std::string::npos) << s.error;
  }
}

TEST(SimCommand, BadScenarioExitsTwoWithOneLine) {
  for (const auto& c : test::bad_input_cases("bad_scenarios")) {
    std::string err;
    EXPECT_EQ(test::run_command(test::aca_binary() + " sim --scenario " + c.path, &err), 2);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

TEST(SimCommand, BadCameraExitsTwo) {
  std::string err;
  EXPECT_EQ(test::run_command(test::aca_binary() + " sim --scenario " + test::source_dir() +
                                  "/scenarios/paper.toml --camera lidar",
                              &err),
            2);
  EXPECT_NE(err.find("--camera must be skeleton or depth"), std::string::npos) << err;
}

// One run of a suite alone: the same line as in the whole suite, and its trace; a run the suite
// does not have, or a number that is none, is refused.
TEST(SimCommand, SuiteRunAloneMatchesTheSuiteAndOutOfRangeIsRefused) {
  const std::string suite = test::aca_binary() + " sim --suite 3 --seed 4 --config " +
                            test::source_dir() + "/config/sim.toml";
  const test::CommandOutput whole = test::run_with_output(suite);
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::string csv = test::binary_dir() + "/suite_only.csv";
  const test::CommandOutput alone = test::run_with_output(suite + " --only 2 --telemetry " + csv);
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const std::string line = alone.output.substr(0, alone.output.find('\n'));
  EXPECT_EQ(line.rfind("suite 4/2 ", 0), 0u) << alone.output;
  EXPECT_NE(whole.output.find(line), std::string::npos) << whole.output << "\n---\n" << line;
  std::ifstream trace(csv);
  EXPECT_EQ(
      std::count(std::istreambuf_iterator<char>(trace), std::istreambuf_iterator<char>(), '\n'),
      1 + 5000);  // header + 20 s of 4 ms cycles
  std::string err;
  EXPECT_EQ(test::run_command(suite + " --only 3", &err), 2);
  EXPECT_NE(err.find("--only 3 is not a run of --suite 3"), std::string::npos) << err;
  EXPECT_EQ(test::run_command(suite + " --only x", &err), 2);
}

TEST(SimCommand, UnknownOptionExitsTwo) {
  EXPECT_EQ(test::run_command(test::aca_binary() + " sim --scenario x.toml --frobnicate", nullptr),
            2);
}

TEST(SimCommand, WritesTheReportFields) {
  const std::string report = test::binary_dir() + "/sim_command_report.json";
  ASSERT_EQ(test::run_command(test::aca_binary() + " sim --scenario " + test::source_dir() +
                                  "/scenarios/paper.toml --report " + report,
                              nullptr),
            0);
  std::ifstream in(report);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* field :
       {"\"cycles\"", "\"overruns\"", "\"heap_allocations_in_loop\": 0",
        "\"stack_high_water_bytes\"", "\"cycle_compute_us\"", "\"p50\"", "\"p99\"", "\"p999\"",
        "\"max\"", "\"final_state\"", "\"stop_reason\"", "\"realtime_factor\""}) {
    EXPECT_NE(json.find(field), std::string::npos) << field;
  }
}

}  // namespace
}  // namespace aca

namespace aca {
namespace {

// repeat_s: the whole script comes round again, so a soak has people coming and going.
TEST(Scenario, RepeatedWalkerComesAndGoesEveryPeriod) {
  const auto s = sim::load_scenario_text(
      "duration_s = 100.0\n[[human]]\nkind = \"scripted\"\nstart_base_m = [3.0, 0.0]\n"
      "enter_s = 2.0\nleave_s = 6.0\nrepeat_s = 10.0\n"
      "[[human.waypoint]]\nto_base_m = [1.0, 0.0]\nspeed_mps = 1.0\n",
      "repeat.toml");
  ASSERT_TRUE(s.ok) << s.error;
  const sim::ScriptedHuman& h = s.scenario.scripted_humans.front();
  EXPECT_FALSE(h.at(1.0).present);
  EXPECT_TRUE(h.at(3.0).present);
  EXPECT_FALSE(h.at(7.0).present);
  EXPECT_TRUE(h.at(13.0).present);  // the next round
  EXPECT_FALSE(h.at(17.0).present);
  const auto hip = static_cast<std::size_t>(index(Joint::kHipCenter));
  EXPECT_NEAR((h.at(53.5).joint_base_m[hip] - h.at(3.5).joint_base_m[hip]).norm(), 0.0, 1e-9);
}

TEST(Scenario, RepeatShorterThanTheVisitIsRefused) {
  const auto s = sim::load_scenario_text(
      "duration_s = 10.0\n[[human]]\nkind = \"scripted\"\nstart_base_m = [3.0, 0.0]\n"
      "enter_s = 2.0\nleave_s = 30.0\nrepeat_s = 10.0\n",
      "repeat_bad.toml");
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("leave_s"), std::string::npos) << s.error;
}

TEST(Scenario, HostFaultKindsLoad) {
  for (const char* kind : {"overrun_burst", "perception_hang", "master_killed"}) {
    const auto s = sim::load_scenario_text(std::string("duration_s = 4.0\n[[fault]]\nkind = \"") +
                                               kind + "\"\nstart_s = 1.0\nduration_s = 0.5\n",
                                           "host_faults.toml");
    ASSERT_TRUE(s.ok) << s.error;
    EXPECT_STREQ(sim::to_string(s.scenario.faults.front().kind), kind);
    EXPECT_FALSE(sim::fault_active(s.scenario, s.scenario.faults.front().kind, from_seconds(0.9)));
    EXPECT_TRUE(sim::fault_active(s.scenario, s.scenario.faults.front().kind, from_seconds(1.2)));
    EXPECT_FALSE(sim::fault_active(s.scenario, s.scenario.faults.front().kind, from_seconds(1.5)));
  }
}

}  // namespace
}  // namespace aca
