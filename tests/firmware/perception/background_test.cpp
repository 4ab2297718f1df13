// The background on frames of the simulated Kinect (platform/sim/kinect, the paper's camera pose,
// sensor noise): the stored background and its check against the live scene, learning that never
// takes a person in, lasting static changes, and the verdicts of bad frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "core/rt_state.hpp"
#include "firmware/common/camera_pose.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/sim/human/scripted_human.hpp"
#include "platform/sim/kinect/example_scene.hpp"

namespace aca::perception {
namespace {

ACA_RT_STATE Perception g_perception;
StoredBackground g_stored;  // test data, not the loop's state
// Noisy renderings of one still scene, played in turn (the same frame twice in a row would be a
// stuck stream, FrameVerdict::kRepeated).
constexpr int kVariants = 4;
std::array<hal::DepthFrame, kVariants> g_variants;  // test data
ACA_RT_STATE hal::DepthFrame g_frame;

// A person standing still at horizontal distance d from the camera, facing it, inside the fence.
std::vector<sim::Cylinder> standing_person(double d, const Eigen::Isometry3d& base_from_kinect) {
  const Eigen::Vector3d axis = base_from_kinect.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d dir = axis.head<2>().normalized();
  const Eigen::Vector2d cam = base_from_kinect.translation().head<2>();
  sim::ScriptedHumanSpec spec;
  spec.start_base_m = cam + d * dir;
  spec.waypoints.push_back({cam + d * dir, 1.0, 10.0});
  const sim::HumanTruth truth = sim::ScriptedHuman(spec).at(1.0);
  std::vector<sim::Cylinder> body;
  for (int child = 1; child < kJointCount; ++child) {
    const Eigen::Vector3d& a =
        truth.joint_base_m[static_cast<std::size_t>(kJointParent[static_cast<std::size_t>(child)])];
    const Eigen::Vector3d& b = truth.joint_base_m[static_cast<std::size_t>(child)];
    body.push_back({a, b, bone_radius(child, (b - a).norm())});
  }
  return body;
}

class Background : public ::testing::Test {
 protected:
  void SetUp() override {
    base_from_kinect_ = base_from_kinect(CameraMount{});
    renderer_ = renderer_at(base_from_kinect_, 11);
    config_.up_kinect =
        (base_from_kinect_.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
    g_perception.configure(config_);
    for (const sim::Capsule& c : scene_.arm)
      arm_.push_back(Capsule{c.a_base_m, c.b_base_m, c.radius_m});
    g_frame.missing_pixels = 0;
  }
  static std::unique_ptr<sim::KinectRenderer> renderer_at(const Eigen::Isometry3d& pose,
                                                          std::uint64_t seed) {
    return std::make_unique<sim::KinectRenderer>(KinectResolution::k640x480,
                                                 sim::default_cell_background(), pose, seed);
  }
  const PerceptionResult& process(sim::KinectRenderer& renderer,
                                  std::span<const sim::Cylinder> human) {
    renderer.render(sim::KinectScene{scene_.arm, human}, g_frame.depth_mm);
    return next();
  }
  const PerceptionResult& process(std::span<const sim::Cylinder> human = {}) {
    return process(*renderer_, human);
  }
  const PerceptionResult& next() {
    ++g_frame.sequence;
    g_frame.capture_time += 33'333'333;
    return g_perception.process(g_frame, arm_, base_from_kinect_);
  }
  void learn_empty() {
    for (int i = 0; i < config_.learn_frames; ++i) {
      ASSERT_EQ(process().verdict, FrameVerdict::kLearning);
    }
  }
  // The empty cell's background, stored, then restored into a freshly configured perception.
  void restore_stored_empty_cell() {
    learn_empty();
    g_perception.background().save(g_stored);
    ASSERT_EQ(check_stored_background(g_stored), nullptr);
    g_perception.configure(config_);
    ASSERT_TRUE(g_perception.restore_background(g_stored));
  }
  // Each variant a fresh noisy rendering of the same scene.
  void render_variants(std::span<const sim::Cylinder> human) {
    for (hal::DepthFrame& f : g_variants)
      renderer_->render(sim::KinectScene{scene_.arm, human}, f.depth_mm);
  }
  const PerceptionResult& process_variant(int i) {
    g_frame.depth_mm = g_variants[static_cast<std::size_t>(i % kVariants)].depth_mm;
    return next();
  }

  PerceptionConfig config_;
  Eigen::Isometry3d base_from_kinect_;
  std::unique_ptr<sim::KinectRenderer> renderer_;
  sim::ExampleScene scene_ = sim::example_scene();
  std::vector<Capsule> arm_;
};

TEST_F(Background, StoredBackgroundSeesAPersonInViewAtBootFromTheFirstFrame) {
  restore_stored_empty_cell();
  const std::vector<sim::Cylinder> person = standing_person(2.0, base_from_kinect_);
  for (int i = 0; i < config_.check_frames; ++i) {
    const PerceptionResult& r = process(person);
    ASSERT_EQ(r.verdict, FrameVerdict::kChecking) << i;
    EXPECT_LT(r.farther_share, 0.01f) << "a person in front hides the background, never moves it";
  }
  for (int i = 0; i < 10; ++i) {
    const PerceptionResult& r = process(person);
    ASSERT_EQ(r.verdict, FrameVerdict::kProcessed);
    EXPECT_TRUE(r.skeleton.person_detected) << i;
  }
  EXPECT_EQ(g_perception.result().verdict_counts[static_cast<int>(FrameVerdict::kChecking)],
            static_cast<std::uint32_t>(config_.check_frames));
}

TEST_F(Background, StoredBackgroundOfAnotherCameraPoseIsRefused) {
  restore_stored_empty_cell();
  // The camera turned by 3 degrees (yaw) since the background was stored.
  CameraMount moved;
  moved.yaw_rad += 3.0 * M_PI / 180.0;
  const std::unique_ptr<sim::KinectRenderer> bumped = renderer_at(base_from_kinect(moved), 12);
  float share = 0.0f;
  for (int i = 0; i < config_.check_frames; ++i) share = process(*bumped, {}).farther_share;
  std::printf("  3 degree yaw: %.1f %% of the compared cells farther than the stored background\n",
              100.0 * share);
  EXPECT_EQ(g_perception.result().verdict, FrameVerdict::kBackgroundRefused);
  // Refused for good: the same cell seen right again does not bring it back.
  EXPECT_EQ(process().verdict, FrameVerdict::kBackgroundRefused);
  EXPECT_FALSE(g_perception.result().skeleton.person_detected);
}

TEST_F(Background, CorruptStoredBackgroundIsRefusedAndNeverLearnedInstead) {
  learn_empty();
  g_perception.background().save(g_stored);
  g_stored.mean_mm[1234] = std::nanf("");
  int cell = -1;
  EXPECT_NE(check_stored_background(g_stored, &cell), nullptr);
  EXPECT_EQ(cell, 1234);
  g_perception.configure(config_);
  EXPECT_FALSE(g_perception.restore_background(g_stored));
  for (int i = 0; i < config_.learn_frames + 2; ++i) {
    EXPECT_EQ(process().verdict, FrameVerdict::kBackgroundRefused) << i;
  }
  g_stored.mean_mm[1234] = 2000.0f;
  g_stored.valid[7] = static_cast<std::uint16_t>(g_stored.frames + 1);
  EXPECT_NE(check_stored_background(g_stored), nullptr);
  g_stored.valid[7] = 0;
  g_stored.frames = 0;
  EXPECT_NE(check_stored_background(g_stored), nullptr);
}

// Issue 16: without a stored background, a person standing still in the cell from boot on is
// never learned into it. 10 minutes at 30 Hz, every frame.
TEST_F(Background, PersonStandingStillFromBootIsDetectedInEveryFrameFor10Minutes) {
  const std::vector<sim::Cylinder> person = standing_person(2.0, base_from_kinect_);
  render_variants(person);
  for (int i = 0; i < config_.learn_frames; ++i) {
    ASSERT_EQ(process_variant(i).verdict, FrameVerdict::kLearning);
  }
  constexpr int kFrames = 10 * 60 * 30;
  int missed = 0, first_missed = -1;
  for (int i = 0; i < kFrames; ++i) {
    const PerceptionResult& r = process_variant(i);
    ASSERT_EQ(r.verdict, FrameVerdict::kProcessed) << i;
    if (!r.skeleton.person_detected) {
      ++missed;
      if (first_missed < 0) first_missed = i;
    }
  }
  std::printf("  standing still from boot: missed in %d of %d frames (first %d)\n", missed, kFrames,
              first_missed);
  EXPECT_EQ(missed, 0);
}

// The same person walking in after an empty-cell start and standing still 10 minutes.
TEST_F(Background, PersonStandingStillAfterAnEmptyStartIsNeverAbsorbed) {
  learn_empty();
  const std::vector<sim::Cylinder> person = standing_person(2.0, base_from_kinect_);
  render_variants(person);
  int missed = 0;
  for (int i = 0; i < 10 * 60 * 30; ++i)
    missed += process_variant(i).skeleton.person_detected ? 0 : 1;
  EXPECT_EQ(missed, 0);
}

// Without the no-absorb rule's fence (everything outside it, as the old learning took every
// cell), the same person at boot is learned and never seen: the test above can fail.
TEST_F(Background, WithoutTheFenceAPersonAtBootIsLearnedAway) {
  config_.fence_min_base_m = Eigen::Vector3f::Constant(100.0f);
  config_.fence_max_base_m = Eigen::Vector3f::Constant(101.0f);
  g_perception.configure(config_);
  const std::vector<sim::Cylinder> person = standing_person(2.0, base_from_kinect_);
  render_variants(person);
  for (int i = 0; i < config_.learn_frames; ++i) process_variant(i);
  int detected = 0;
  for (int i = 0; i < 30; ++i) detected += process_variant(i).skeleton.person_detected ? 1 : 0;
  EXPECT_EQ(detected, 0);
}

// A box put down in the cell is an obstacle (never a person) until it has stayed
// absorb_after_s, then background.
TEST_F(Background, BoxPutDownIsAnObstacleUntilAbsorbAfterThenBackground) {
  config_.absorb_after_s = 2.0f;
  g_perception.configure(config_);
  learn_empty();
  // A 0.3 m drum lying on the floor 1.8 m in front of the camera.
  const std::vector<sim::Cylinder> person = standing_person(1.8, base_from_kinect_);
  const Eigen::Vector3d at(person[0].a_base_m.x(), person[0].a_base_m.y(), 0.15);
  const std::vector<sim::Cylinder> box = {
      {at - Eigen::Vector3d(0.2, 0.0, 0.0), at + Eigen::Vector3d(0.2, 0.0, 0.0), 0.15}};
  render_variants(box);
  const int frames_needed = static_cast<int>(std::lround(config_.absorb_after_s * kFrameRateHz));
  int obstacle_frames = 0;
  for (int i = 0; i < frames_needed - 1; ++i) {
    const PerceptionResult& r = process_variant(i);
    EXPECT_EQ(r.candidates, 0) << "a box is no person";

    obstacle_frames += r.untracked_nearest.empty() ? 0 : 1;
  }
  EXPECT_EQ(obstacle_frames, frames_needed - 1) << "an obstacle until absorbed";
  for (int i = 0; i < 10; ++i) process_variant(i);
  const PerceptionResult& r = process_variant(3);
  EXPECT_TRUE(r.untracked_nearest.empty());
  EXPECT_LT(r.foreground_cells, kGridCells / 200);
}

// Bad frames (issue 16 part 6): each a defined verdict, counted, never "nobody here".
TEST_F(Background, BadFramesGetTheirVerdictsAndAreCounted) {
  restore_stored_empty_cell();
  for (int i = 0; i < config_.check_frames; ++i) process();
  ASSERT_EQ(process().verdict, FrameVerdict::kProcessed);
  g_frame.missing_pixels = hal::kDepthPixels / 2;  // a short read
  EXPECT_EQ(next().verdict, FrameVerdict::kTruncated);
  g_frame.missing_pixels = 0;
  g_frame.depth_mm.fill(hal::kNoDepth);  // all 2047 raw: no reading anywhere
  EXPECT_EQ(next().verdict, FrameVerdict::kNoReadings);
  g_frame.depth_mm.fill(450);  // a hand 0.45 m in front of the lens over the whole view
  const PerceptionResult& blocked = next();
  EXPECT_EQ(blocked.verdict, FrameVerdict::kViewBlocked);
  EXPECT_FALSE(blocked.skeleton.person_detected);
  ASSERT_EQ(process().verdict, FrameVerdict::kProcessed) << "the view back: processed again";
  CameraMount bumped_mount;
  bumped_mount.yaw_rad += 3.0 * M_PI / 180.0;
  const std::unique_ptr<sim::KinectRenderer> bumped =
      renderer_at(base_from_kinect(bumped_mount), 3);
  const PerceptionResult& shifted = process(*bumped, {});
  std::printf("  bumped 3 degrees (yaw): %.1f %% of the compared cells farther\n",
              100.0 * shifted.farther_share);
  EXPECT_EQ(shifted.verdict, FrameVerdict::kSceneShifted);
  EXPECT_EQ(process().verdict, FrameVerdict::kSceneShifted) << "latched: the camera moved";
  const auto& n = g_perception.result().verdict_counts;
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kTruncated)], 1u);
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kNoReadings)], 1u);
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kViewBlocked)], 1u);
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kSceneShifted)], 2u);
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kProcessed)], 2u);
  EXPECT_EQ(n[static_cast<int>(FrameVerdict::kChecking)],
            static_cast<std::uint32_t>(config_.check_frames));
}

// A person, however near, hides the background and never moves it: no bump, no blocked view.
TEST_F(Background, APersonNearTheCameraIsNoBumpAndNoBlockedView) {
  learn_empty();
  for (double d : {0.8, 1.2, 2.0, 3.0}) {
    const PerceptionResult& r = process(standing_person(d, base_from_kinect_));
    EXPECT_EQ(r.verdict, FrameVerdict::kProcessed) << d;
    EXPECT_LT(r.farther_share, config_.scene_shift_share / 4) << d;
  }
}

}  // namespace
}  // namespace aca::perception
