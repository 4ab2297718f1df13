// Cost of one simulated Kinect frame: the paper's camera pose, the default cell, the arm and one
// person (example_scene.hpp). The simulation renders 30 frames per simulated second and must run
// 20x faster than real time, so a frame's budget is well under 1.5 ms. BM_RenderDepth640Empty
// (background only) in the same run separates the per-pixel sensor model from the primitives.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "firmware/common/camera_pose.hpp"
#include "platform/sim/kinect/example_scene.hpp"

namespace {

using aca::sim::KinectRenderer;
using aca::sim::KinectResolution;

void render_loop(benchmark::State& state, KinectResolution resolution, bool with_primitives) {
  const auto renderer =
      std::make_unique<KinectRenderer>(resolution, aca::sim::default_cell_background(),
                                       aca::base_from_kinect(aca::CameraMount{}), 1);
  const aca::sim::ExampleScene example = aca::sim::example_scene();
  const aca::sim::KinectScene scene = with_primitives ? example.scene() : aca::sim::KinectScene{};
  std::vector<std::uint16_t> out(renderer->pixel_count());
  for (auto _ : state) {
    renderer->render(scene, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

void BM_RenderDepth640(benchmark::State& state) {
  render_loop(state, KinectResolution::k640x480, true);
}
void BM_RenderDepth320(benchmark::State& state) {
  render_loop(state, KinectResolution::k320x240, true);
}
void BM_RenderDepth640Empty(benchmark::State& state) {
  render_loop(state, KinectResolution::k640x480, false);
}

BENCHMARK(BM_RenderDepth640)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderDepth320)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderDepth640Empty)->Unit(benchmark::kMicrosecond);

}  // namespace
