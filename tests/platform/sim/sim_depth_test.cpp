// The simulated cell's depth path: renderer -> perception -> UKF and the nearest depth point, in
// the real control loop; the start held while the background is learned; a run recorded as a
// fakenect recording and replayed through the real libfreenect (fakenect) backend.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/config/config_loader.hpp"
#include "platform/sim/sim_runner.hpp"
#include "platform/sim/sim_world.hpp"
#include "tests/platform/sim/sim_test_inputs.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca {
namespace {

namespace fs = std::filesystem;

using test::scenario_from;
using test::sim_config;

// The paper's scenario with the depth camera selected in its [sensor] section.
sim::Scenario paper_with_depth() {
  sim::Scenario s = sim::load_scenario(test::source_dir() + "/scenarios/paper.toml").scenario;
  s.sensor.camera = sim::SimCamera::kDepth;
  return s;
}

// When the supervisor first entered `state` (-1: never).
double first_entry_s(const sim::SimRun& run, SupervisorState state) {
  for (const SupervisorTransition& t : run.report.transitions) {
    if (t.to == state) return to_seconds(t.time);
  }
  return -1.0;
}

double run_start_s(const sim::SimRun& run) {
  return first_entry_s(run, SupervisorState::kRun);
}

// 4 s of the depth camera with one camera fault from 2 s on.
sim::SimRun run_with_camera_fault(const char* kind) {
  return sim::run_scenario(
      sim_config(),
      scenario_from("fault.toml", std::string("duration_s = 4.0\n[sensor]\ncamera = \"depth\"\n"
                                              "[[fault]]\nkind = \"") +
                                      kind + "\"\nstart_s = 2.0\n"),
      {});
}

TEST(SimDepth, ScenarioSelectsTheCameraAndTheConfigIsTheFallback) {
  Config config = sim_config();
  sim::Scenario s = scenario_from("plain.toml", "duration_s = 1.0\n");
  EXPECT_FALSE(sim::uses_depth_camera(config, s));
  config.camera.backend = CameraBackend::kSimDepth;
  EXPECT_TRUE(sim::uses_depth_camera(config, s));
  s = scenario_from("skel.toml", "duration_s = 1.0\n[sensor]\ncamera = \"skeleton\"\n");
  EXPECT_FALSE(sim::uses_depth_camera(config, s));
  s = scenario_from("depth.toml",
                    "duration_s = 1.0\n[sensor]\ncamera = \"depth\"\nresolution = \"640x480\"\n");
  EXPECT_EQ(s.sensor.resolution, KinectResolution::k640x480);
  EXPECT_TRUE(sim::uses_depth_camera(sim_config(), s));
}

// The whole paper scenario through the depth path: the person is found and tracked, the arm
// avoids and keeps D_HR_min, the loop never touches the heap.
TEST(SimDepth, PaperScenarioThroughPerceptionAvoidsWithoutHeap) {
  const sim::SimRun run = sim::run_scenario(sim_config(), paper_with_depth(), {});
  ASSERT_TRUE(run.ok) << run.error;
  const report::RunReport& r = run.report;
  EXPECT_EQ(r.camera, "sim_depth 320x240");
  EXPECT_EQ(r.heap_allocations_in_loop, 0u);
  EXPECT_GT(r.measurements, 600u);           // every processed frame is fused (30 Hz)
  EXPECT_GT(r.person_frames_detected, 120);  // he is in view for ~5 s (150 frames) and leaves
  EXPECT_LE(r.person_frames_detected, r.person_frames);
  // Every frame's verdict is counted in the report: the background's frames, then processed ones.
  using perception::FrameVerdict;
  const auto frames_of = [&](FrameVerdict v) {
    return r.perception_verdicts[static_cast<std::size_t>(v)];
  };
  EXPECT_EQ(frames_of(FrameVerdict::kLearning), 30u);
  EXPECT_GE(frames_of(FrameVerdict::kProcessed), r.measurements);
  EXPECT_EQ(frames_of(FrameVerdict::kSceneShifted) + frames_of(FrameVerdict::kViewBlocked) +
                frames_of(FrameVerdict::kNoReadings),
            0u);
  report::JsonWriter json;
  json.begin_object();
  report::write_fields(json, r);
  json.end_object();
  EXPECT_NE(json.str().find("\"perception_verdicts\""), std::string::npos);
  EXPECT_GT(r.avoidance_number, 0);
  EXPECT_GE(r.true_min_separation_m, 0.2);
  // Torso joints are what the body model fits best (docs/perception.md).
  const double hip = r.skeleton_error_mm[static_cast<std::size_t>(index(Joint::kHipCenter))];
  EXPECT_GT(hip, 0.0);
  EXPECT_LT(hip, 250.0);
}

TEST(SimDepth, SameSeedGivesIdenticalTelemetryAndTheDepthPathDiffersFromTheSkeletonPath) {
  const sim::Scenario depth = paper_with_depth();
  const auto a = sim::run_scenario(sim_config(), depth, {}).report.telemetry_hash;
  EXPECT_EQ(a, sim::run_scenario(sim_config(), depth, {}).report.telemetry_hash);
  sim::Scenario skeleton = depth;
  skeleton.sensor.camera = sim::SimCamera::kSkeleton;
  EXPECT_NE(a, sim::run_scenario(sim_config(), skeleton, {}).report.telemetry_hash);
}

// Perception sees nobody during its first 30 frames (1 s): the arm waits for the background
// unless the scene was declared empty.
TEST(SimDepth, StartWaitsForTheBackgroundUnlessTheSceneIsDeclaredEmpty) {
  const sim::Scenario s =
      scenario_from("empty.toml", "duration_s = 2.0\n[sensor]\ncamera = \"depth\"\n");
  Config config = sim_config();
  const sim::SimRun waits = sim::run_scenario(config, s, {});
  ASSERT_TRUE(waits.ok) << waits.error;
  EXPECT_GE(run_start_s(waits), 29.0 / 30.0);
  config.camera.empty_at_start = true;
  const sim::SimRun declared = sim::run_scenario(config, s, {});
  EXPECT_GE(run_start_s(declared), 0.0);
  EXPECT_LT(run_start_s(declared), 0.5);
}

TEST(SimDepth, CameraDropoutStopsTheArm) {
  const sim::SimRun run = run_with_camera_fault("sensor_dropout");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "camera_stalled");
}

// Frames that keep coming on time but are byte copies of the last one (a stuck stream: the
// camera itself sees nothing wrong) say nothing new: SAFE_STOP once the stall timeout (0.5 s)
// has passed since the last real frame.
TEST(SimDepth, FrozenFramesStopTheArmAtTheStallTimeout) {
  const sim::SimRun run = run_with_camera_fault("frozen_frames");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "camera_stalled");
  EXPECT_NEAR(first_entry_s(run, SupervisorState::kSafeStop), 2.0 + 0.5, 0.05);
}

// A frame without a single reading says nothing about the cell: SAFE_STOP as soon as that frame
// arrives (the camera's latency after its capture), long before the stall timeout (0.5 s) would
// notice anything.
TEST(SimDepth, FrameWithoutReadingsStopsTheArmAtOnce) {
  const sim::SimRun run = run_with_camera_fault("blank_frames");
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.report.final_state, "SAFE_STOP");
  EXPECT_EQ(run.report.stop_reason, "camera_stalled");
  const double stop_s = first_entry_s(run, SupervisorState::kSafeStop);
  const sim::LatencySpec latency = sim::sensor_latency(sim::SensorSpec{}, true);
  EXPECT_GE(stop_s, 2.0 + to_seconds(latency.mean_ns - 3 * latency.jitter_ns));
  // The first blank frame (30 Hz), its latency, and a cycle for perception.
  EXPECT_LT(stop_s, 2.0 + 1.0 / 30.0 + to_seconds(latency.max_ns()) + 0.008);
  // ... and the report counts the blank frames under their verdict.
  EXPECT_GT(
      run.report
          .perception_verdicts[static_cast<std::size_t>(perception::FrameVerdict::kNoReadings)],
      0u);
}

double safe_stop_s(const sim::SimRun& run) {
  for (const SupervisorTransition& t : run.report.transitions) {
    if (t.to == SupervisorState::kSafeStop) return to_seconds(t.time);
  }
  return -1.0;
}

// A frame reaches perception the camera's latency after its capture, and perception's result
// reaches the loop camera.perception_latency_ms after that, never in the arrival's own cycle.
// The first blank frame is captured at 2.0 s. Without either latency its SAFE_STOP comes one
// cycle later; 16 ms later still with 20 ms of perception; with a 50 ms camera (no jitter) the
// frame arrives in the step of 2.052 s and the stop comes a cycle after that.
TEST(SimDepth, PerceptionResultReachesTheLoopAfterTheModelledLatencies) {
  const auto scenario = [](const char* latency_ms) {
    return scenario_from("blank_latency.toml",
                         std::string("duration_s = 2.5\n[sensor]\ncamera = \"depth\"\n"
                                     "latency_jitter_ms = 0\nlatency_ms = ") +
                             latency_ms + "\n[[fault]]\nkind = \"blank_frames\"\nstart_s = 2.0\n");
  };
  Config config = sim_config();
  config.camera.perception_latency_s = 0.0;
  const double immediate = safe_stop_s(sim::run_scenario(config, scenario("0"), {}));
  const double camera_late = safe_stop_s(sim::run_scenario(config, scenario("50"), {}));
  config.camera.perception_latency_s = 0.020;
  const double late = safe_stop_s(sim::run_scenario(config, scenario("0"), {}));
  EXPECT_NEAR(immediate, 2.004, 1e-6);
  EXPECT_NEAR(late, 2.020, 1e-6);
  EXPECT_NEAR(camera_late, 2.056, 1e-6);
}

TEST(SimDepth, RecordNeedsTheDepthCamera) {
  sim::SimOutputs out;
  out.record_dir = (fs::temp_directory_path() / "aca_no_record").string();
  const sim::SimRun run =
      sim::run_scenario(sim_config(), scenario_from("s.toml", "duration_s = 1.0\n"), out);
  EXPECT_FALSE(run.ok);
  EXPECT_NE(run.error.find("depth"), std::string::npos);
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// `aca sim --record DIR` writes the frames; `aca perceive` replays them through the real
// libfreenect API of Debian's fakenect library and gets every one of them back.
TEST(SimDepth, RecordedRunReplaysThroughTheRealFakenect) {
  const fs::path dir = fs::temp_directory_path() / ("aca_sim_record_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string scenario =
      test::write_temp_file("rec.toml", "duration_s = 1.2\nconfig = \"" + test::source_dir() +
                                            "/config/sim.toml\"\n[sensor]\ncamera = \"depth\"\n"
                                            "latency_ms = 0\n");  // every frame arrives in time
  const std::string sim = test::aca_binary() + " sim --scenario " + scenario + " --record " +
                          dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(sim.c_str()), 0) << sim;
  std::ifstream index(dir / "INDEX.txt");
  int frames = 0;
  for (std::string line; std::getline(index, line);) {
    ASSERT_TRUE(fs::exists(dir / line)) << line;
    ++frames;
  }
  EXPECT_EQ(frames, 36);  // 30 Hz over 1.2 s
  const std::string json = (dir / "perceive.json").string();
  const std::string perceive = "timeout 60 " + test::aca_binary() + " perceive --recording " +
                               dir.string() + " --json " + json + " > /dev/null 2>&1";
  const int status = std::system(perceive.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << perceive;
  EXPECT_EQ(WEXITSTATUS(status), 0) << perceive;
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(count(text.str(), "\"index\""), frames);
  EXPECT_EQ(count(text.str(), "\"learning\": true"), 30);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aca
