// Cost of perception on one 640x480 depth frame (target <= 5 ms on one core):
//   BM_PerceptionFrame           the simulated cell: the arm (6 capsules, self-filter on) and one
//                                person at 1.2 m from the robot, seen from the paper's pose;
//   BM_PerceptionFrameCloseUp    the real recording's frame 120: a person 1 m from the camera
//                                filling half the image (about 33k foreground cells, the worst
//                                case for the per-point work), with the same 6 capsules, in
//                                the camera's frame as `aca perceive` runs without --config;
//   BM_PerceptionFrameEmpty      the simulated cell with nobody in it: the per-cell floor;
//   BM_PerceptionFrameTwoPeople  the simulated cell with the example's two people in view (the
//                                perception issue's speed case: <= 3 ms with the model fit);
//   ...ModelFit                  the same frame with a tracker's prediction: the body model fit
//                                (from the prediction and from the initialisation) on top. The
//                                prediction is the frame's own initialisation (10-15 cm off).
// Each learns the background from 30 empty frames first, then processes two frames of the same
// scene in turn (two noisy renderings; real frames 120 and 121): perception skips a frame that
// repeats the previous one byte for byte (a stuck stream), so one frame alone measures nothing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "core/rt_state.hpp"
#include "firmware/common/camera_pose.hpp"
#include "firmware/perception/perception.hpp"
#include "platform/sim/kinect/example_scene.hpp"
#include "tests/support/paths.hpp"

namespace {

using aca::perception::Perception;

ACA_RT_STATE Perception g_perception;
ACA_RT_STATE aca::hal::DepthFrame g_bench_frame;
ACA_RT_STATE aca::hal::DepthFrame g_bench_frame_next;  // the same scene, the next frame
ACA_RT_STATE aca::hal::DepthFrame g_learn_frame;

std::vector<aca::Capsule> arm_capsules(const aca::sim::ExampleScene& scene) {
  std::vector<aca::Capsule> arm;
  for (const auto& c : scene.arm) arm.push_back({c.a_base_m, c.b_base_m, c.radius_m});
  return arm;
}

void run(benchmark::State& state, const std::vector<aca::Capsule>& arm,
         const Eigen::Isometry3d& base_from_kinect, const aca::perception::PerceptionConfig& config,
         bool with_prior = false) {
  g_perception.configure(config);
  for (int i = 0; i < config.learn_frames; ++i) {
    g_perception.process(g_learn_frame, arm, base_from_kinect);
  }
  // With the fit, each tracked person (two tracks, as the loop runs them) is fitted from his
  // own prior.
  aca::perception::SkeletonPrior prior, second_prior;
  if (with_prior) {
    const auto& first = g_perception.process(g_bench_frame, arm, base_from_kinect);
    prior.joint_kinect_m = first.skeleton.joint_kinect_m;
    prior.valid = true;
    second_prior.joint_kinect_m = first.second_skeleton.joint_kinect_m;
    second_prior.valid = first.second_skeleton.person_detected;
  }
  bool next = with_prior;  // the prior's frame was the last one
  for (auto _ : state) {
    const auto& r = g_perception.process(next ? g_bench_frame_next : g_bench_frame, arm,
                                         base_from_kinect, with_prior ? &prior : nullptr,
                                         second_prior.valid ? &second_prior : nullptr);
    benchmark::DoNotOptimize(&r);
    next = !next;
  }
  if (g_perception.result().verdict != aca::perception::FrameVerdict::kProcessed) {
    const auto& r = g_perception.result();
    static char why[96];
    std::snprintf(why, sizeof(why), "%s (foreground %d, arm %d cells)",
                  aca::perception::to_string(r.verdict), r.foreground_cells, r.robot_cells);
    state.SkipWithError(why);
  }
  state.counters["model_fit"] =
      (g_perception.result().skeleton_source == aca::perception::SkeletonSource::kModelFit ? 1
                                                                                           : 0) +
      (g_perception.result().second_skeleton_source == aca::perception::SkeletonSource::kModelFit
           ? 1
           : 0);
  state.counters["candidates"] = g_perception.result().candidates;
  state.counters["fg_cells"] = g_perception.result().foreground_cells;
}

void sim_frames(int people) {
  const Eigen::Isometry3d pose = aca::base_from_kinect(aca::CameraMount{});
  auto renderer = std::make_unique<aca::sim::KinectRenderer>(
      aca::KinectResolution::k640x480, aca::sim::default_cell_background(), pose, 3);
  const aca::sim::ExampleScene scene = aca::sim::example_scene();
  renderer->render({}, g_learn_frame.depth_mm);
  renderer->render(scene.scene(people), g_bench_frame.depth_mm);
  renderer->render(scene.scene(people), g_bench_frame_next.depth_mm);
}

aca::perception::PerceptionConfig sim_config() {
  aca::perception::PerceptionConfig config;
  const Eigen::Isometry3d pose = aca::base_from_kinect(aca::CameraMount{});
  config.up_kinect = (pose.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
  return config;
}

void BM_PerceptionFrame(benchmark::State& state) {
  sim_frames(1);
  run(state, arm_capsules(aca::sim::example_scene()), aca::base_from_kinect(aca::CameraMount{}),
      sim_config());
}

void BM_PerceptionFrameModelFit(benchmark::State& state) {
  sim_frames(1);
  run(state, arm_capsules(aca::sim::example_scene()), aca::base_from_kinect(aca::CameraMount{}),
      sim_config(), true);
}

void BM_PerceptionFrameTwoPeople(benchmark::State& state) {
  sim_frames(2);
  run(state, arm_capsules(aca::sim::example_scene()), aca::base_from_kinect(aca::CameraMount{}),
      sim_config());
}

void BM_PerceptionFrameTwoPeopleModelFit(benchmark::State& state) {
  sim_frames(2);
  run(state, arm_capsules(aca::sim::example_scene()), aca::base_from_kinect(aca::CameraMount{}),
      sim_config(), true);
}

void BM_PerceptionFrameEmpty(benchmark::State& state) {
  sim_frames(0);
  run(state, arm_capsules(aca::sim::example_scene()), aca::base_from_kinect(aca::CameraMount{}),
      sim_config());
}

bool load_recording_frame(int n, aca::hal::DepthFrame& frame) {
  const std::string dir = aca::test::shared_dir() + "/data/kinect/openiss-walkin";
  std::ifstream index(dir + "/INDEX.txt");
  std::string name;
  for (int i = 0; i <= n; ++i) std::getline(index, name);
  std::ifstream file(dir + "/" + name, std::ios::binary);
  std::string header;
  std::getline(file, header);
  std::vector<std::uint16_t> raw(aca::hal::kDepthPixels);
  file.read(reinterpret_cast<char*>(raw.data()), aca::hal::kDepthPixels * 2);
  for (int i = 0; i < aca::hal::kDepthPixels; ++i) {
    const double mm = aca::raw_to_mm(raw[i]);
    frame.depth_mm[i] = mm > 0.0 ? static_cast<std::uint16_t>(mm + 0.5) : aca::hal::kNoDepth;
  }
  return static_cast<bool>(file);
}

void BM_PerceptionFrameCloseUp(benchmark::State& state) {
  if (!load_recording_frame(0, g_learn_frame) || !load_recording_frame(120, g_bench_frame) ||
      !load_recording_frame(121, g_bench_frame_next)) {
    state.SkipWithError("shared/data/kinect/openiss-walkin not found");
    return;
  }
  run(state, arm_capsules(aca::sim::example_scene()), Eigen::Isometry3d::Identity(),
      aca::perception::PerceptionConfig{});
}

void BM_PerceptionFrameCloseUpModelFit(benchmark::State& state) {
  if (!load_recording_frame(0, g_learn_frame) || !load_recording_frame(120, g_bench_frame) ||
      !load_recording_frame(121, g_bench_frame_next)) {
    state.SkipWithError("shared/data/kinect/openiss-walkin not found");
    return;
  }
  run(state, arm_capsules(aca::sim::example_scene()), Eigen::Isometry3d::Identity(),
      aca::perception::PerceptionConfig{}, true);
}

BENCHMARK(BM_PerceptionFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameModelFit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameTwoPeople)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameTwoPeopleModelFit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameCloseUp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameCloseUpModelFit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptionFrameEmpty)->Unit(benchmark::kMillisecond);

}  // namespace
