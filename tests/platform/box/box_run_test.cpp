// The real-time runner with depth cameras: `aca run` with the freenect backend on the real
// OpenISS recording through Debian's fakenect (the real libfreenect API), and the simulated
// Kinect (sim_depth) through the perception thread in this process. Perception runs on its own
// thread; the loop only takes its results.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "platform/box/box_runner.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/paced_cell.hpp"
#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFakenectLib = ACA_FAKENECT_DIR;  // pkg-config libfreenect libdir

using CommandRun = test::CommandOutput;

// `aca run ARGS` on fakenect playing `recording` (the environment fakenect needs, as a user
// would set it), with a hard timeout so that a hang fails the test.
CommandRun aca_run_on_fakenect(const std::string& recording, const std::string& arguments) {
  return test::run_with_output(std::string("env LD_LIBRARY_PATH=") + kFakenectLib +
                               " FAKENECT_PATH='" + recording + "' timeout 60 " +
                               test::aca_binary() + " run " + arguments);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A top-level number of the report ("key": value); NaN when absent.
double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": *(-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

std::string json_text(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": *\"([^\"]*)\""))) return "";
  return m[1];
}

// The real recording (180 frames, 6.4 s): every frame through the perception thread, the person
// found where perception alone finds them (docs/perception.md: frames 68 and 71-179), each
// processed frame fused by the UKF, no heap in either thread, and the recording's end seen as a
// lost camera: SAFE_STOP, not a hang.
TEST(BoxRun, FreenectCameraOnTheWalkinRecordingThroughFakenect) {
  const std::string recording = test::shared_dir() + "/data/kinect/openiss-walkin";
  ASSERT_TRUE(fs::exists(recording + "/INDEX.txt")) << recording;
  const fs::path report = fs::temp_directory_path() / ("aca_box_run_" + std::to_string(getpid()));
  const CommandRun r = aca_run_on_fakenect(
      recording, "--config " + test::source_dir() + "/config/fakenect_walkin.toml" +
                     " --no-rt --duration 8.5 --report " + report.string());
  // The recording's end is a camera loss: exit status 4 (platform/box/exit_status.hpp).
  ASSERT_EQ(r.exit_code, 4) << r.output;
  const std::string json = read_text(report);
  fs::remove(report);
  const double frames = json_number(json, "perception_frames");
  const double with_person = json_number(json, "perception_frames_with_person");
  EXPECT_GE(frames, 170) << json;  // latest-wins may skip a frame on a loaded host
  EXPECT_LE(frames, 180);
  EXPECT_GE(with_person, 95) << json;
  EXPECT_LE(with_person, frames - 30 - 15) << json;  // never while learning nor in the empty room
  // Each result after learning is fused, but for the last one and, on a loaded host, one that a
  // newer result replaced in the latest-wins mailbox while the control thread was late.
  EXPECT_GE(json_number(json, "measurements"), frames - 30 - 3) << json;
  EXPECT_EQ(json_number(json, "heap_allocations_in_loop"), 0) << json;
  EXPECT_EQ(json_text(json, "final_state"), "SAFE_STOP");
  EXPECT_NE(json.find("\"reason\": \"camera_lost\""), std::string::npos) << json;
  EXPECT_NE(r.output.find("perception thread: "), std::string::npos) << r.output;
}

TEST(BoxRun, FreenectRecordingThatDoesNotExistIsARunTimeError) {
  const CommandRun r = aca_run_on_fakenect(
      "/nonexistent/recording",
      "--config " + test::source_dir() + "/config/fakenect_walkin.toml --no-rt --duration 1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("camera: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("INDEX.txt"), std::string::npos) << r.output;
}

// The simulated Kinect on the box runner: rendered in the world's step on the control thread,
// relayed to the perception thread, its results back through the mailbox: ~30 frames a second,
// each timed on the perception thread, the UKF fed after the background is learned.
TEST(BoxRun, SimDepthCameraThroughThePerceptionThread) {
  config::LoadResult loaded = config::load_config(test::source_dir() + "/config/sim.toml");
  ASSERT_TRUE(loaded.config) << loaded.error;
  Config config = *loaded.config;
  config.camera.backend = CameraBackend::kSimDepth;
  config.camera.empty_at_start = true;
  const sim::ScenarioLoad scenario =
      sim::load_scenario(test::source_dir() + "/scenarios/paper.toml");
  ASSERT_TRUE(scenario.ok) << scenario.error;
  sim::Scenario s = scenario.scenario;
  s.sensor.camera = sim::SimCamera::kFromConfig;
  box::BoxOptions options;
  options.use_rt = false;
  options.max_cycles = 750;  // 3 s
  options.cell = sim::paced_cell_for(config, &s);
  const box::BoxRun run = box::run_realtime(config, options);
  ASSERT_TRUE(run.ok) << run.error;
  ASSERT_NE(run.perception, nullptr);
  const auto frames = static_cast<double>(run.perception->frames());
  // 30 Hz over the run's periods: its cycles (750, then the orderly shutdown's) and the
  // boundaries a late cycle skipped (a loaded host), less the frames still in flight at the end
  // (the camera's latency).
  const double run_s = 0.004 * static_cast<double>(run.report.cycles + run.missed_wakeups);
  EXPECT_GE(frames, 0.8 * 3 * 30);
  EXPECT_LE(frames, run_s * 30 + 1);
  EXPECT_EQ(run.perception->frame_time().count(), run.perception->frames());
  EXPECT_GE(static_cast<double>(run.report.measurements), frames - 30 - 2);
  EXPECT_EQ(run.report.heap_allocations_in_loop, 0u);
  std::string faults;
  for (const report::RunReport::Fault& f : run.report.faults)
    faults +=
        f.kind + " joint " + std::to_string(f.joint) + " at " + std::to_string(f.t_s) + " s; ";
  EXPECT_EQ(run.report.final_state, "SAFE_STOP") << faults;
  EXPECT_EQ(run.report.stop_reason, "stop_commanded") << faults;
}

}  // namespace
}  // namespace aca
