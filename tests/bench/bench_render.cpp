// Cost of one simulated Kinect frame: the paper's camera pose, the default cell, the arm and 0, 1
// or 2 people (example_scene.hpp), at 320x240 and 640x480. The simulation renders 30 frames per
// simulated second and should run 50x faster than real time through the depth path (issue 15),
// renderer, perception and loop together: a frame's share is well under 0.7 ms.
//   BM_RenderFrame/W/P       the renderer alone, W = 320 or 640 pixels wide, P people + the arm
//   BM_RenderFrameEmpty/W    the background only: the per-pixel sensor model alone
//   BM_SimCameraFrame/P      what the simulated cell pays per frame: SimDepthCamera at 320x240
//                            (the sim's default) into the 640x480 hal::DepthFrame
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "firmware/common/camera_pose.hpp"
#include "platform/sim/kinect/example_scene.hpp"
#include "platform/sim/sim_depth_camera.hpp"

namespace {

using aca::sim::KinectRenderer;
using aca::KinectResolution;

KinectResolution resolution_of(std::int64_t width) {
  return width == 640 ? KinectResolution::k640x480 : KinectResolution::k320x240;
}

void render_loop(benchmark::State& state, KinectResolution resolution,
                 const aca::sim::KinectScene& scene) {
  const auto renderer =
      std::make_unique<KinectRenderer>(resolution, aca::sim::default_cell_background(),
                                       aca::base_from_kinect(aca::CameraMount{}), 1);
  std::vector<std::uint16_t> out(static_cast<std::size_t>(renderer->pixel_count()));
  for (auto _ : state) {
    renderer->render(scene, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  std::int64_t readings = 0;
  for (const std::uint16_t mm : out) readings += mm != 0 ? 1 : 0;
  state.counters["readings"] = static_cast<double>(readings);
}

void BM_RenderFrame(benchmark::State& state) {
  const aca::sim::ExampleScene example = aca::sim::example_scene();
  render_loop(state, resolution_of(state.range(0)),
              example.scene(static_cast<int>(state.range(1))));
}

void BM_RenderFrameEmpty(benchmark::State& state) {
  render_loop(state, resolution_of(state.range(0)), aca::sim::KinectScene{});
}

void BM_SimCameraFrame(benchmark::State& state) {
  const aca::sim::ExampleScene example = aca::sim::example_scene();
  const aca::sim::KinectScene scene = example.scene(static_cast<int>(state.range(0)));
  const auto camera = std::make_unique<aca::sim::SimDepthCamera>(
      aca::sim::default_cell_background(), aca::base_from_kinect(aca::CameraMount{}), 1,
      KinectResolution::k320x240);
  std::int64_t frame = 0;
  for (auto _ : state) {
    // Exactly the camera's due times (start + k / 30 s): one new frame per iteration.
    camera->render_if_due(frame++ * 1'000'000'000 / 30, scene);
    benchmark::DoNotOptimize(camera->latest());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_RenderFrame)
    ->ArgNames({"width", "people"})
    ->ArgsProduct({{320, 640}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderFrameEmpty)->ArgName("width")->Arg(320)->Arg(640)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimCameraFrame)->ArgName("people")->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
