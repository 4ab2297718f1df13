// SimDepthCamera: 30 Hz pacing in simulated time, double buffering, faults and status.
#include <gtest/gtest.h>

#include <memory>

#include "platform/sim/kinect/example_scene.hpp"
#include "platform/sim/sim_depth_camera.hpp"
#include "tests/platform/sim/kinect/kinect_test_scenes.hpp"

namespace aca::sim {
namespace {

std::unique_ptr<SimDepthCamera> make_camera() {
  return std::make_unique<SimDepthCamera>(default_cell_background(),
                                          base_from_kinect(CameraMount{}), 5);
}

// Steps the simulation in 1 ms cycles over [from, to) and counts the frames produced.
int run(SimDepthCamera& camera, TimeNs from, TimeNs to, const KinectScene& scene) {
  int frames = 0;
  for (TimeNs t = from; t < to; t += kNsPerMs) frames += camera.render_if_due(t, scene) ? 1 : 0;
  return frames;
}

TEST(SimDepthCamera, ThirtyFramesPerSimulatedSecond) {
  auto camera = make_camera();
  const ExampleScene example = example_scene();
  EXPECT_EQ(camera->latest(), nullptr);
  EXPECT_EQ(run(*camera, 0, 1'000'000'000, example.scene()), 30);
  EXPECT_EQ(run(*camera, 1'000'000'000, 10'000'000'000, example.scene()), 270);
  const hal::DepthFrame* frame = camera->latest();
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(frame->sequence, 299u);
  EXPECT_NEAR(static_cast<double>(frame->capture_time), 299.0 * 1e9 / 30.0, 1e6);
  EXPECT_EQ(camera->status(), hal::CameraStatus::kStreaming);
}

TEST(SimDepthCamera, LatestFrameStaysUntouchedUntilTheNextCall) {
  auto camera = make_camera();
  const ExampleScene example = example_scene();
  ASSERT_TRUE(camera->render_if_due(0, example.scene()));
  const hal::DepthFrame* held = camera->latest();
  const hal::DepthFrame copy = *held;
  ASSERT_TRUE(camera->render_if_due(SimDepthCamera::kFramePeriod + 1, example.scene()));
  EXPECT_EQ(held->sequence, copy.sequence);
  EXPECT_EQ(held->depth_mm, copy.depth_mm);
  const hal::DepthFrame* next = camera->latest();
  EXPECT_EQ(next->sequence, copy.sequence + 1);
  EXPECT_NE(next->depth_mm, copy.depth_mm);  // fresh noise
}

TEST(SimDepthCamera, DropoutStallsThenRecovers) {
  auto camera = make_camera();
  const KinectScene scene{};
  run(*camera, 0, 500 * kNsPerMs, scene);
  const std::uint32_t before = camera->latest()->sequence;
  camera->set_fault(CameraFault::kDropout);
  EXPECT_EQ(run(*camera, 500 * kNsPerMs, 550 * kNsPerMs, scene), 0);
  EXPECT_EQ(camera->status(), hal::CameraStatus::kStreaming);  // not yet 3 periods
  EXPECT_EQ(run(*camera, 550 * kNsPerMs, 1000 * kNsPerMs, scene), 0);
  EXPECT_EQ(camera->status(), hal::CameraStatus::kStalled);
  EXPECT_EQ(camera->latest()->sequence, before);
  camera->set_fault(CameraFault::kNone);
  const int resumed = run(*camera, 1000 * kNsPerMs, 1100 * kNsPerMs, scene);
  EXPECT_EQ(resumed, 3);
  EXPECT_EQ(camera->status(), hal::CameraStatus::kStreaming);
  // The sequence counts frames produced: no gap for the frames that never came.
  EXPECT_EQ(camera->latest()->sequence, before + 3);
}

TEST(SimDepthCamera, FrozenFramesRepeatContentWithNewSequence) {
  auto camera = make_camera();
  ExampleScene example = example_scene();
  run(*camera, 0, 100 * kNsPerMs, example.scene());
  const hal::DepthFrame last_good = *camera->latest();
  camera->set_fault(CameraFault::kFrozen);
  example.human[1].radius_m = 0.3;  // the scene changes, the frames must not
  for (TimeNs t = 100 * kNsPerMs; t < 400 * kNsPerMs; t += kNsPerMs) {
    if (!camera->render_if_due(t, example.scene())) continue;
    const hal::DepthFrame* frame = camera->latest();
    EXPECT_GT(frame->sequence, last_good.sequence);
    EXPECT_GT(frame->capture_time, last_good.capture_time);
    EXPECT_EQ(frame->depth_mm, last_good.depth_mm);
  }
  EXPECT_EQ(camera->status(), hal::CameraStatus::kStreaming);
  camera->set_fault(CameraFault::kNone);
  run(*camera, 400 * kNsPerMs, 440 * kNsPerMs, example.scene());
  EXPECT_NE(camera->latest()->depth_mm, last_good.depth_mm);
}

TEST(SimDepthCamera, NoDeviceIsReportedAtOnce) {
  auto camera = make_camera();
  run(*camera, 0, 100 * kNsPerMs, KinectScene{});
  camera->set_fault(CameraFault::kNoDevice);
  EXPECT_EQ(camera->status(), hal::CameraStatus::kNoDevice);
  EXPECT_EQ(run(*camera, 100 * kNsPerMs, 300 * kNsPerMs, KinectScene{}), 0);
}

TEST(SimDepthCamera, SameSeedSameStream) {
  auto a = make_camera();
  auto b = make_camera();
  const ExampleScene example = example_scene();
  for (TimeNs t = 0; t < 200 * kNsPerMs; t += kNsPerMs) {
    ASSERT_EQ(a->render_if_due(t, example.scene()), b->render_if_due(t, example.scene()));
  }
  EXPECT_EQ(a->latest()->depth_mm, b->latest()->depth_mm);
}

}  // namespace
}  // namespace aca::sim
