// The aca binary: aca commission on the simulated cell writes the record, a wrongly set-up drive
// makes it exit 1 naming the joint; aca check-config warns about box.toml's unmeasured keys;
// aca run on a cell that needs commissioning stays in reduced speed without a valid record and
// may leave it with one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca::test {
namespace {

class CommissionCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "commission_cmd_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
    record_ = dir_ + "/record.toml";
    config_ = dir_ + "/cell.toml";
    std::ofstream(config_) << "[rt]\nenabled = false\n[drives.bus]\nbackend = \"sim\"\n"
                           << "[commissioning]\nrequired = true\nrecord = \"" << record_ << "\"\n";
  }
  CommandOutput aca(const std::string& args) const {
    return run_with_output(aca_binary() + " " + args + " 2>&1");
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string dir_, record_, config_;
};

TEST_F(CommissionCommand, HelpExitsZeroWithUsage) {
  const CommandOutput r = aca("commission --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("usage: aca commission --config FILE"), std::string::npos);
}

TEST_F(CommissionCommand, WritesACompleteRecordOnACorrectCell) {
  const CommandOutput r = aca("commission --config " + config_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* step : {"drives", "jog", "limits", "path", "kinect_pose", "background"})
    EXPECT_NE(r.output.find(std::string(step)), std::string::npos) << step;
  EXPECT_NE(r.output.find("complete: aca run may run at full speed"), std::string::npos)
      << r.output;
  const std::string record = read(record_);
  EXPECT_NE(record.find("config_hash = 'fnv1a64:"), std::string::npos) << record;
  EXPECT_NE(record.find("[steps.jog.measured]"), std::string::npos);
  EXPECT_NE(record.find("direction_ok = [true, true, true, true, true, true]"), std::string::npos)
      << record;
}

TEST_F(CommissionCommand, AnInvertedDriveFailsWithTheJointAndExitsOne) {
  const CommandOutput r = aca("commission --config " + config_ + " --sim-inverted 4");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("jog          FAIL  J4: the encoder (0x6063) moved"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("step jog failed"), std::string::npos) << r.output;
}

TEST_F(CommissionCommand, OneStepUpdatesItsTableAndKeepsTheOthers) {
  ASSERT_EQ(aca("commission --config " + config_ + " --sim-zero-shift 5:1.5").exit_code, 1);
  EXPECT_NE(read(record_).find("J5: position actual (0x6064) is +1.500 deg off"),
            std::string::npos);
  const CommandOutput r = aca("commission --config " + config_ + " --step jog");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("limits"), std::string::npos) << r.output;  // only the jog ran
  EXPECT_NE(r.output.find("complete"), std::string::npos) << r.output;
}

TEST_F(CommissionCommand, BadOptionsExitTwo) {
  EXPECT_EQ(aca("commission").exit_code, 2);
  EXPECT_EQ(aca("commission --config " + config_ + " --step dance").exit_code, 2);
  EXPECT_EQ(aca("commission --config " + config_ + " --sim-inverted 7").exit_code, 2);
  EXPECT_EQ(aca("commission --config " + config_ + " --sim-zero-shift 2").exit_code, 2);
}

TEST_F(CommissionCommand, CheckConfigWarnsAboutEveryUnmeasuredKeyOfBoxToml) {
  const std::string box = source_dir() + "/config/box.toml";
  const CommandOutput r = run_with_output(aca_binary() + " check-config " + box + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(box + ":"), std::string::npos);
  EXPECT_NE(r.output.find(": drives.joints.direction: warning: still the shipped default"),
            std::string::npos)
      << r.output;
  int warnings = 0;
  for (std::size_t at = 0; (at = r.output.find("warning:", at)) != std::string::npos; ++at)
    ++warnings;
  EXPECT_EQ(warnings, 12) << r.output;
  // The simulated cell needs no commissioning: no warnings.
  const CommandOutput sim =
      run_with_output(aca_binary() + " check-config " + source_dir() + "/config/sim.toml 2>&1");
  EXPECT_EQ(sim.exit_code, 0);
  EXPECT_EQ(sim.output.find("warning"), std::string::npos) << sim.output;
}

TEST_F(CommissionCommand, RunIsLockedToReducedSpeedWithoutAValidRecord) {
  const std::string report = dir_ + "/run.json";
  const std::string run =
      "run --config " + config_ + " --no-rt --dry-run --duration 0.3 --report " + report;
  CommandOutput r = aca(run);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no commissioning record: reduced speed only"), std::string::npos)
      << r.output;
  EXPECT_NE(read(report).find("\"full_speed_locked\": true"), std::string::npos) << read(report);

  ASSERT_EQ(aca("commission --config " + config_).exit_code, 0);
  r = aca(run);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("reduced speed only"), std::string::npos) << r.output;
  const std::string json = read(report);
  EXPECT_NE(json.find("\"full_speed_locked\": false"), std::string::npos) << json;
  // The first motion after commissioning starts in reduced speed all the same.
  EXPECT_NE(json.find("\"reduced_speed_at_start\": true"), std::string::npos) << json;

  std::ofstream(record_) << "format = 1\nthis is not toml\n";
  r = aca(run);
  EXPECT_NE(r.output.find(record_ + ":2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(treated as no record): reduced speed only"), std::string::npos)
      << r.output;
}

// The first `frames` entries of a recording, linked into a folder of their own.
std::string first_frames(const std::string& recording, const std::string& dir, int frames) {
  std::filesystem::create_directories(dir);
  std::ifstream in(recording + "/INDEX.txt");
  std::ofstream index(dir + "/INDEX.txt");
  std::string line;
  for (int i = 0; i < frames && std::getline(in, line); ++i) {
    index << line << "\n";
    std::filesystem::create_symlink(recording + "/" + line, dir + "/" + line);
  }
  return dir;
}

// The background step through perception on the OpenISS walk-in recording: its first 50 frames
// (30 learning, 20 of the empty room) pass; 100 frames, in which the person walks in, fail.
TEST_F(CommissionCommand, TheBackgroundStepOnARealRecording) {
  const std::string walkin = shared_dir() + "/data/kinect/openiss-walkin";
  if (!std::filesystem::exists(walkin + "/INDEX.txt")) GTEST_SKIP() << "no " << walkin;
  // The office is no cell of ours: its fence is put out of view (still [commissioning]), so
  // every cell is learned, the empty start the operator vouches for (as the recording tests do:
  // with the default fence a piece of the office stands where a person would).
  std::ofstream(config_, std::ios::app)
      << "cell_min_base_m = [9.0, 9.0, 9.0]\ncell_max_base_m = [10.0, 10.0, 10.0]\n"
      << "[camera]\nbackend = \"freenect\"\n";
  const std::string step = "commission --config " + config_ + " --step background --background ";
  CommandOutput r = aca(step + first_frames(walkin, dir_ + "/empty", 50));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(
      r.output.find("background   PASS  the empty cell's background learned; nobody seen in 20"),
      std::string::npos)
      << r.output;
  r = aca(step + first_frames(walkin, dir_ + "/walkin", 100));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(
      r.output.find("background   FAIL  the empty cell is not empty to perception: a person in"),
      std::string::npos)
      << r.output;
}

// The ctl's status JSON of a running aca run on socket, once its loop has published one ("" in
// timeout_s otherwise).
std::string ctl_status(const std::string& socket, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    const CommandOutput r =
        run_with_output("timeout 5 " + aca_binary() + " ctl --socket " + socket + " status");
    if (r.exit_code == 0 && r.output.find("\"state\"") != std::string::npos) return r.output;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return "";
}

// reduced-speed off through aca ctl, then the mode the loop is in: without a valid record the
// command is refused (exit 1) and the mode stays; with one it is taken (so the check can fail).
TEST_F(CommissionCommand, CtlCannotLeaveReducedSpeedWithoutARecord) {
  const std::string socket = dir_ + "/aca.sock";
  std::ofstream(config_, std::ios::app) << "[operator]\nsocket_path = \"" << socket << "\"\n";
  const auto speed_mode_after_off = [&](int expected_ctl_exit) {
    ChildProcess child(aca_binary() + " run --no-rt --config " + config_ + " --duration 20");
    const std::string before = ctl_status(socket, 10.0);
    EXPECT_NE(before.find("\"reduced_speed\": true"), std::string::npos) << before;
    // Not a second master on the running controller's bus.
    const CommandOutput beside =
        run_with_output(aca_binary() + " commission --config " + config_ + " 2>&1");
    EXPECT_EQ(beside.exit_code, 1);
    EXPECT_NE(
        beside.output.find("aca run is running (it answers on " + socket + "): stop it first"),
        std::string::npos)
        << beside.output;
    const CommandOutput off =
        run_with_output(aca_binary() + " ctl --socket " + socket + " reduced-speed off 2>&1");
    EXPECT_EQ(off.exit_code, expected_ctl_exit) << off.output;
    if (expected_ctl_exit != 0) {
      EXPECT_NE(off.output.find("no valid commissioning record"), std::string::npos) << off.output;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // 75 cycles
    return ctl_status(socket, 5.0);
  };
  std::string s = speed_mode_after_off(1);
  EXPECT_NE(s.find("\"reduced_speed\": true"), std::string::npos) << s;
  EXPECT_NE(s.find("\"full_speed_locked\": true"), std::string::npos) << s;

  ASSERT_EQ(aca("commission --config " + config_).exit_code, 0);
  s = speed_mode_after_off(0);
  EXPECT_NE(s.find("\"reduced_speed\": false"), std::string::npos) << s;
  EXPECT_NE(s.find("\"full_speed_locked\": false"), std::string::npos) << s;
}

}  // namespace
}  // namespace aca::test
