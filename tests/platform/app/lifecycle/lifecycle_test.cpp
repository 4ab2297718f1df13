// `aca run`'s lifecycle on the simulated cell, as a user or a service manager sees it (issue 17):
// a dry run never enables a drive, each way a run ends has its exit status, SIGTERM is an
// orderly shutdown whose frames are in the CAN log; and the CLI conventions (--help on every
// command, --version).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca::test {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string json_value(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": *(\"[^\"]*\"|[^,}\\n]+)")))
    return "";
  return m[1];
}

// config/sim.toml (simulated drives and skeleton sensor) with a camera stall timeout of 2 s: a
// loaded host stalls the paced cell for a few hundred ms at times, which must not end these runs
// as a camera loss (each case that wants one makes it last longer).
std::string test_config() {
  static const std::string path = [] {
    std::string text = read_text(source_dir() + "/config/sim.toml");
    const std::string key = "stall_timeout_s = 0.5";
    const std::size_t at = text.find(key);
    if (at != std::string::npos) text.replace(at, key.size(), "stall_timeout_s = 2.0");
    return write_temp_file("sim_lifecycle.toml", text);
  }();
  return path;
}

// `aca run` on that cell, its report read back. A hard timeout fails a hang.
struct RunResult {
  CommandOutput out;
  std::string report;
};
RunResult aca_run(const std::string& name, const std::string& arguments,
                  const std::string& prefix = "") {
  const std::string report = write_temp_file(name + ".json", "");
  RunResult r;
  r.out = run_with_output(prefix + "timeout -s KILL 30 " + aca_binary() + " run --config " +
                          test_config() + " --no-rt --report " + report + " " + arguments);
  r.report = read_text(report);
  return r;
}

TEST(AcaRun, DryRunNeverEnablesADrive) {
  const RunResult r = aca_run("dry", "--dry-run --duration 1");
  ASSERT_EQ(r.out.exit_code, 0) << r.out.output;
  EXPECT_EQ(json_value(r.report, "dry_run"), "true");
  EXPECT_EQ(json_value(r.report, "drives_ever_enabled"), "false") << r.report;
  EXPECT_EQ(json_value(r.report, "drives_enabled_s"), "null");
  EXPECT_EQ(json_value(r.report, "shutdown_complete"), "true");
  EXPECT_NE(r.out.output.find("none ever"), std::string::npos) << r.out.output;
}

// A run that starts enables the drives within a second of the process start (not the
// machine's uptime), and a run that reaches its --duration is a clean stop.
TEST(AcaRun, DrivesEnabledIsTimedFromTheProcessStartAndTheEndIsClean) {
  const RunResult r = aca_run("run", "--duration 1");
  ASSERT_EQ(r.out.exit_code, 0) << r.out.output;
  EXPECT_EQ(json_value(r.report, "drives_ever_enabled"), "true");
  const double enabled_s = std::stod(json_value(r.report, "drives_enabled_s"));
  EXPECT_GT(enabled_s, 0.05);  // 24 SDO steps a drive, at one a cycle
  EXPECT_LT(enabled_s, 10.0);  // config, cell and stack set-up included; not an uptime
  EXPECT_EQ(json_value(r.report, "exit_status"), "0");
}

std::string scenario_with_fault(const std::string& name, const std::string& fault) {
  return write_temp_file(name + ".toml", "duration_s = 6.0\n[[fault]]\n" + fault);
}

TEST(AcaRun, FaultExitsThree) {
  const std::string s =
      scenario_with_fault("drive_fault", "kind = \"drive_fault\"\nstart_s = 0.6\ntarget = 2\n");
  const RunResult r = aca_run("fault", "--duration 1.2 --scenario " + s);
  EXPECT_EQ(r.out.exit_code, 3) << r.out.output;
  EXPECT_EQ(json_value(r.report, "final_state"), "\"FAULT\"");
  EXPECT_NE(r.out.output.find("exit status 3"), std::string::npos) << r.out.output;
}

TEST(AcaRun, CameraLossExitsFour) {
  const std::string s = scenario_with_fault(
      "dropout", "kind = \"sensor_dropout\"\nstart_s = 0.3\nduration_s = 5.0\n");
  const RunResult r = aca_run("camera", "--duration 3 --scenario " + s);
  EXPECT_EQ(r.out.exit_code, 4) << r.out.output;
  EXPECT_EQ(json_value(r.report, "stop_reason"), "\"camera_stalled\"");
}

// One line of `candump -l`: "(time) can0 ID#DATA".
struct Frame {
  unsigned id = 0;
  std::string data;
};
std::vector<Frame> read_canlog(const std::string& path) {
  std::vector<Frame> frames;
  std::ifstream in(path);
  std::string line;
  const std::regex pattern("^\\([0-9.]+\\) can0 ([0-9A-F]+)#([0-9A-FR]*)$");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, pattern))
      frames.push_back({static_cast<unsigned>(std::stoul(m[1], nullptr, 16)), m[2]});
  }
  return frames;
}

// Index of the first frame at or after `from` with this id whose data starts with `prefix`.
long find_frame(const std::vector<Frame>& f, long from, unsigned id, const std::string& prefix) {
  for (long i = from; i < static_cast<long>(f.size()); ++i) {
    if (f[static_cast<std::size_t>(i)].id == id &&
        f[static_cast<std::size_t>(i)].data.rfind(prefix, 0) == 0)
      return i;
  }
  return -1;
}

// SIGTERM mid-run: the arm ramps to standstill and holds (the last enabled RPDOs repeat one
// target), every drive gets shutdown (controlword 0x0006) then disable voltage (0x0000) and
// reports switch on disabled, then NMT enter pre-operational goes to all nodes; exit 0.
TEST(AcaRun, SigtermIsAnOrderlyShutdown) {
  const std::string canlog = write_temp_file("sigterm.log", "");
  const RunResult r =
      aca_run("sigterm", "--canlog " + canlog, "timeout --preserve-status -s TERM 2.5 ");
  ASSERT_EQ(r.out.exit_code, 0) << r.out.output;
  EXPECT_EQ(json_value(r.report, "stop_reason"), "\"stop_commanded\"");
  EXPECT_EQ(json_value(r.report, "shutdown_complete"), "true");
  const std::vector<Frame> f = read_canlog(canlog);
  ASSERT_GT(f.size(), 1000u);
  const long nmt = find_frame(f, 0, 0x000, "8000");
  ASSERT_GE(nmt, 0) << "no NMT enter pre-operational";
  for (unsigned node = 1; node <= 6; ++node) {
    const unsigned rpdo = 0x200 + node;
    const long enabled = find_frame(f, 0, rpdo, "0F00");
    const long shutdown = find_frame(f, enabled, rpdo, "0600");
    const long disable = find_frame(f, shutdown, rpdo, "0000");
    ASSERT_GE(enabled, 0) << node;
    ASSERT_GT(shutdown, enabled) << node;
    ASSERT_GT(disable, shutdown) << node;
    EXPECT_GT(nmt, disable) << node;
    // Held before the shutdown: the last two enabled RPDOs carry the same target.
    long last = -1, before = -1;
    for (long i = 0; i < shutdown; ++i) {
      if (f[static_cast<std::size_t>(i)].id == rpdo &&
          f[static_cast<std::size_t>(i)].data.rfind("0F00", 0) == 0) {
        before = last;
        last = i;
      }
    }
    ASSERT_GE(before, 0);
    EXPECT_EQ(f[static_cast<std::size_t>(last)].data, f[static_cast<std::size_t>(before)].data)
        << node;
    // The drive's last TPDO before the NMT command: switch on disabled (statusword 0x40 bits).
    long tpdo = -1;
    for (long i = 0; i < nmt; ++i) {
      if (f[static_cast<std::size_t>(i)].id == 0x180 + node) tpdo = i;
    }
    ASSERT_GE(tpdo, 0);
    const unsigned sw =
        std::stoul(f[static_cast<std::size_t>(tpdo)].data.substr(0, 2), nullptr, 16);
    EXPECT_EQ(sw & 0x4F, 0x40u) << node << " " << f[static_cast<std::size_t>(tpdo)].data;
  }
  // The master's heartbeat went out (node 127, operational) all along.
  EXPECT_GE(find_frame(f, 0, 0x77F, "05"), 0);
}

// --help and -h on every command: its usage on stdout, exit 0, nothing else run or opened.
TEST(AcaCli, HelpOnEveryCommandExitsZeroWithItsUsage) {
  for (const char* command : {"check-config", "track-eval", "sim", "suite-merge", "run",
                              "cycletime", "perceive", "calibrate"}) {
    for (const char* flag : {"--help", "-h"}) {
      const CommandOutput r =
          run_with_output(aca_binary() + " " + command + " " + flag + " 2>/dev/null");
      EXPECT_EQ(r.exit_code, 0) << command << " " << flag << ": " << r.output;
      EXPECT_EQ(r.output.rfind(std::string("usage: aca ") + command, 0), 0u)
          << command << " " << flag << ": " << r.output;
    }
  }
  const CommandOutput run = run_with_output(aca_binary() + " run --config x.toml --help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* code : {"exit status:", "  0  clean stop", "  2  bad command line", "  3  FAULT",
                           "  4  camera loss", "  5  missed deadline"}) {
    EXPECT_NE(run.output.find(code), std::string::npos) << code << "\n" << run.output;
  }
  EXPECT_EQ(run_with_output(aca_binary() + " --help").exit_code, 0);
  EXPECT_EQ(run_with_output(aca_binary() + " run --bogus").exit_code, 2);
}

TEST(AcaCli, VersionPrintsTheVersionAndTheCommit) {
  for (const char* form : {"--version", "version"}) {
    const CommandOutput r = run_with_output(aca_binary() + " " + form);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::regex_match(
        r.output, std::regex("aca [0-9]+\\.[0-9]+\\.[0-9]+ \\(git ([0-9a-f]{7,40}|unknown)\\)\n")))
        << r.output;
  }
}

}  // namespace
}  // namespace aca::test
