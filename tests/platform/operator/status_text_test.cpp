// The snapshot as JSON and as the terminal's line; and `aca run` printing that line once a
// second when (and only when) its stdout is a terminal.
#include "platform/operator/status_text.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

StatusSnapshot faulted() {
  StatusSnapshot s;
  s.cycle = 42;
  s.state = SupervisorState::kFault;
  s.has_stop_reason = true;
  s.stop_reason = SupervisorEvent::kFollowingError;
  s.separation_m = 0.75;
  s.people = 2;
  s.drive_state.fill(cia402::State::kOperationEnabled);
  s.drive_state[2] = cia402::State::kFault;
  s.cycle_compute_us = 312.4;
  s.tcp_speed_mps = 0.2;
  s.reduced_speed = true;
  s.speed_limit_mps = 0.25;
  return s;
}

TEST(StatusText, JsonCarriesEveryField) {
  const nlohmann::json j = nlohmann::json::parse(op::status_json(faulted()));
  EXPECT_EQ(j["state"], "FAULT");
  EXPECT_EQ(j["stop_reason"], "following_error");
  EXPECT_DOUBLE_EQ(j["separation_m"].get<double>(), 0.75);
  EXPECT_EQ(j["people"], 2);
  ASSERT_EQ(j["drives"].size(), 6u);
  EXPECT_EQ(j["drives"][2]["joint"], 3);
  EXPECT_EQ(j["drives"][2]["state"], "fault");
  EXPECT_EQ(j["drives"][0]["state"], "operation enabled");
  EXPECT_DOUBLE_EQ(j["cycle_compute_us"].get<double>(), 312.4);
  EXPECT_EQ(j["reduced_speed"], true);
}

TEST(StatusText, NobodySeenAndNoStopAreNulls) {
  const nlohmann::json j = nlohmann::json::parse(op::status_json(StatusSnapshot{}));
  EXPECT_TRUE(j["separation_m"].is_null());
  EXPECT_TRUE(j["stop_reason"].is_null());
  EXPECT_EQ(j["state"], "BOOT");
}

TEST(StatusText, TheTerminalLine) {
  const std::string line = op::status_line(faulted());
  EXPECT_NE(line.find("FAULT"), std::string::npos) << line;
  EXPECT_NE(line.find("following_error"), std::string::npos) << line;
  EXPECT_NE(line.find("sep 0.75 m"), std::string::npos) << line;
  EXPECT_NE(line.find("(reduced 0.25)"), std::string::npos) << line;
  EXPECT_NE(line.find("drives 5/6 enabled"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

// script(1) gives `aca run` a pseudo-terminal; piped, the same run prints no status line.
TEST(StatusText, AcaRunPrintsTheLineEverySecondOnATerminalOnly) {
  const std::string run = test::aca_binary() + " run --no-rt --duration 2.3 --config " +
                          test::source_dir() + "/config/sim.toml";
  const test::CommandOutput tty =
      test::run_with_output("timeout 20 script -qec '" + run + "' /dev/null");
  ASSERT_EQ(tty.exit_code, 0) << tty.output;
  // Any state: the line's presence is the point (a loaded host may stop the simulated run).
  const std::regex line("\r\033\\[K(BOOT|READY|RUN|SAFE_STOP|FAULT) +stop");
  const auto lines = std::distance(std::sregex_iterator(tty.output.begin(), tty.output.end(), line),
                                   std::sregex_iterator());
  EXPECT_GE(lines, 2) << tty.output;  // at 0 s (once the loop runs), 1 s and 2 s
  EXPECT_LE(lines, 3) << tty.output;
  const test::CommandOutput piped = test::run_with_output("timeout 20 " + run);
  ASSERT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_EQ(piped.output.find("\033[K"), std::string::npos);
}

}  // namespace
}  // namespace aca
