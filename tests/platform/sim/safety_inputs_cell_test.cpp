// The enabling and e-stop inputs in the simulated cell (inputs.backend = "sim"): the relay's
// faults stop the arm with their reasons, in the cycle that reads them, and a released enabling
// device never lets the arm start.
#include <gtest/gtest.h>

#include "platform/config/config_loader.hpp"
#include "platform/sim/sim_runner.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca {
namespace {

sim::SimRun run_with_relay(const std::string& name, const std::string& faults) {
  auto config = config::load_config(test::source_dir() + "/config/sim.toml");
  EXPECT_TRUE(config.config.has_value());
  config.config->inputs.backend = InputBackend::kSim;
  const sim::ScenarioLoad s =
      sim::load_scenario(test::write_temp_file(name, "duration_s = 3.0\n" + faults));
  EXPECT_TRUE(s.ok) << s.error;
  sim::SimOutputs outputs;
  outputs.empty_cell_reference = false;
  return sim::run_scenario(*config.config, s.scenario, outputs);
}

// The time of the transition into `state`, or -1.
double entered_at(const report::RunReport& r, SupervisorState state) {
  for (const SupervisorTransition& t : r.transitions) {
    if (t.to == state) return to_seconds(t.time);
  }
  return -1.0;
}

TEST(SafetyInputsInTheCell, AHealthyRelayLetsTheArmRun) {
  const sim::SimRun run = run_with_relay("relay_ok.toml", "");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_GT(entered_at(run.report, SupervisorState::kRun), 0.0);
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");  // the scenario's end
  EXPECT_EQ(run.report.stop_reason, "stop_commanded");
}

struct RelayCase {
  const char* kind;
  const char* state;
  const char* reason;
  SupervisorState to;
  double max_delay_s;  // from the fault to the stop
};

class RelayFault : public ::testing::TestWithParam<RelayCase> {};

TEST_P(RelayFault, StopsTheArm) {
  const RelayCase c = GetParam();
  const sim::SimRun run =
      run_with_relay(std::string(c.kind) + ".toml",
                     std::string("[[fault]]\nkind = \"") + c.kind + "\"\nstart_s = 2.0\n");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.report.final_state, c.state) << c.kind;
  EXPECT_EQ(run.report.stop_reason, c.reason) << c.kind;
  const double t = entered_at(run.report, c.to);
  EXPECT_GE(t, 2.0) << c.kind;
  EXPECT_LE(t, 2.0 + c.max_delay_s) << c.kind;
}

// Pressed or released: read in the next cycle (4 ms); silent: lost after the 0.1 s timeout.
INSTANTIATE_TEST_SUITE_P(Relay, RelayFault,
                         ::testing::Values(RelayCase{"estop_pressed", "FAULT", "emergency_stop",
                                                     SupervisorState::kFault, 0.005},
                                           RelayCase{"enabling_released", "SAFE_STOP",
                                                     "enabling_released",
                                                     SupervisorState::kSafeStop, 0.005},
                                           RelayCase{"relay_silent", "FAULT", "safety_input_lost",
                                                     SupervisorState::kFault, 0.11}));

TEST(SafetyInputsInTheCell, TheArmNeverStartsWithTheEnablingDeviceReleased) {
  const sim::SimRun run = run_with_relay(
      "never_enabled.toml", "[[fault]]\nkind = \"enabling_released\"\nstart_s = 0.0\n");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_LT(entered_at(run.report, SupervisorState::kRun), 0.0);
  EXPECT_EQ(run.report.path_cycles, 0.0);
}

}  // namespace
}  // namespace aca
