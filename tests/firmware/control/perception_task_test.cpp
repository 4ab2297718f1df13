// The perception task: each new frame processed once, with the arm's pose at the frame's capture
// time, its result published latest-wins (now, or staged until publish()), taken once.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/rt_state.hpp"
#include "firmware/control/perception_task.hpp"
#include "hal/posix/monotonic_clock.hpp"

namespace aca {
namespace {

// A camera whose frame the test sets; its readings are a flat wall at 2 m.
class TestCamera final : public hal::DepthCamera {
 public:
  hal::CameraStatus status() const override { return hal::CameraStatus::kStreaming; }
  const hal::DepthFrame* latest() override { return any_ ? &frame_ : nullptr; }
  void next(TimeNs capture_time, std::uint16_t depth_mm = 2000) {
    any_ = true;
    ++frame_.sequence;
    frame_.capture_time = capture_time;
    frame_.depth_mm.fill(depth_mm);
  }

 private:
  hal::DepthFrame frame_;
  bool any_ = false;
};

ACA_RT_STATE perception::Perception g_perception;
ACA_RT_STATE PerceptionTask g_task;
TestCamera g_camera;
hal::MonotonicClock g_stopwatch;
const RobotModel g_robot{RobotConfig{}};

void boot() {
  g_perception.configure(perception::PerceptionConfig{});
  g_task.configure(g_robot, Eigen::Isometry3d::Identity(), g_perception, &g_stopwatch);
}

TEST(PerceptionTask, NothingBeforeTheFirstFrameAndEachFrameOnce) {
  boot();
  EXPECT_FALSE(g_task.poll(g_camera));
  EXPECT_EQ(g_task.take(), nullptr);
  g_camera.next(1000);
  ASSERT_TRUE(g_task.poll(g_camera));
  EXPECT_FALSE(g_task.poll(g_camera));  // the same frame again
  const PerceptionMessage* m = g_task.take();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->index, 1u);
  EXPECT_EQ(m->result.skeleton.time_ns, 1000);
  EXPECT_EQ(m->result.verdict, perception::FrameVerdict::kLearning);
  EXPECT_EQ(m->pose, PoseLookup::kEmpty);  // no joints pushed yet: no self-filter
  EXPECT_EQ(g_task.take(), nullptr);       // taken once
  EXPECT_EQ(g_task.frames(), 1u);
  EXPECT_EQ(g_task.frame_time().count(), 1u);
}

TEST(PerceptionTask, LatestWinsAndThePoseIsTheOneAtCaptureTime) {
  boot();
  g_task.history().push(0, JointVector::Zero());
  g_task.history().push(4'000'000, JointVector::Constant(0.4));
  g_camera.next(1'000'000);
  ASSERT_TRUE(g_task.poll(g_camera));
  g_camera.next(3'000'000);
  ASSERT_TRUE(g_task.poll(g_camera));
  const PerceptionMessage* m = g_task.take();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->index, 2u);  // the newer of the two; the older is superseded
  EXPECT_EQ(m->result.skeleton.time_ns, 3'000'000);
  EXPECT_EQ(m->pose, PoseLookup::kInterpolated);
}

TEST(PerceptionTask, StagedResultIsInvisibleUntilPublished) {
  boot();
  g_camera.next(5000);
  ASSERT_TRUE(g_task.poll(g_camera, Publish::kStage));
  EXPECT_TRUE(g_task.staged());
  EXPECT_EQ(g_task.staged_message().result.skeleton.time_ns, 5000);
  EXPECT_EQ(g_task.take(), nullptr);
  g_task.publish();
  EXPECT_FALSE(g_task.staged());
  const PerceptionMessage* m = g_task.take();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->result.skeleton.time_ns, 5000);
  // A new frame while one is staged publishes the staged one first: nothing is lost.
  g_camera.next(6000);
  ASSERT_TRUE(g_task.poll(g_camera, Publish::kStage));
  g_camera.next(7000);
  ASSERT_TRUE(g_task.poll(g_camera, Publish::kStage));
  m = g_task.take();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->result.skeleton.time_ns, 6000);
}

// A blank frame after learning: the verdict the loop turns into SAFE_STOP (camera_stalled).
TEST(PerceptionTask, FrameWithoutReadingsIsReportedAsSuch) {
  boot();
  for (int i = 0; i < perception::PerceptionConfig{}.learn_frames; ++i) {
    g_camera.next(i * 33'000'000);
    ASSERT_TRUE(g_task.poll(g_camera));
  }
  g_camera.next(2'000'000'000, hal::kNoDepth);
  ASSERT_TRUE(g_task.poll(g_camera));
  const PerceptionMessage* m = g_task.take();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->result.verdict, perception::FrameVerdict::kNoReadings);
}

// The box's arrangement: a producer thread polls, the consumer takes; every message the
// consumer sees is newer than the last, and the last one it sees is the last frame's.
TEST(PerceptionTask, ProducerThreadAndConsumerNeverGoBack) {
  boot();
  constexpr int kFrames = 60;
  std::atomic<int> produced{0};
  std::thread producer([&] {
    for (int i = 1; i <= kFrames; ++i) {
      g_camera.next(i * 1000);
      while (!g_task.poll(g_camera)) {
      }
      produced.store(i);
    }
  });
  std::uint64_t last = 0;
  while (produced.load() < kFrames || last < kFrames) {
    if (const PerceptionMessage* m = g_task.take()) {
      ASSERT_GT(m->index, last);
      ASSERT_EQ(m->result.skeleton.time_ns, static_cast<TimeNs>(m->index) * 1000);
      last = m->index;
    }
  }
  producer.join();
  EXPECT_EQ(last, static_cast<std::uint64_t>(kFrames));
}

// The tracker's estimate reaches the task latest-wins and is extrapolated to the frame's capture
// time at constant velocity, moved into the Kinect frame; a lost or stale track is no prior.
TEST(PerceptionTask, TrackIsExtrapolatedToTheCaptureTimeInTheKinectFrame) {
  g_perception.configure(perception::PerceptionConfig{});
  Eigen::Isometry3d base_from_kinect = Eigen::Isometry3d::Identity();
  base_from_kinect.translate(Eigen::Vector3d(2.0, 1.0, 1.5));
  base_from_kinect.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  g_task.configure(g_robot, base_from_kinect, g_perception, &g_stopwatch);
  EXPECT_EQ(g_task.prior_at(0), nullptr);  // nothing published yet
  HumanEstimate h;
  h.tracked = true;
  h.time_ns = from_seconds(1.0);
  for (int j = 0; j < kJointCount; ++j) {
    h.joint_base_m[j] = Eigen::Vector3d(0.1 * j, -0.5, 1.0);
    h.velocity_base_mps[j] = Eigen::Vector3d(1.0, 0.5, 0.0);
  }
  g_task.publish_track(h);
  h.joint_base_m[0].x() += 5.0;  // a newer estimate wins
  h.time_ns = from_seconds(1.01);
  g_task.publish_track(h);
  const perception::SkeletonPrior* p = g_task.prior_at(from_seconds(1.05));
  ASSERT_NE(p, nullptr);
  ASSERT_TRUE(p->valid);
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d expected =
        base_from_kinect.inverse() * (h.joint_base_m[j] + 0.04 * h.velocity_base_mps[j]);
    EXPECT_LT((p->joint_kinect_m[j] - expected).norm(), 1e-9) << j;
  }
  // The horizon is bounded: 0.15 s late extrapolates 0.1 s only; 0.3 s late is no prior.
  p = g_task.prior_at(from_seconds(1.16));
  ASSERT_NE(p, nullptr);
  EXPECT_LT((p->joint_kinect_m[3] -
             base_from_kinect.inverse() * (h.joint_base_m[3] + 0.1 * h.velocity_base_mps[3]))
                .norm(),
            1e-9);
  EXPECT_EQ(g_task.prior_at(from_seconds(1.31)), nullptr);
  h.tracked = false;
  g_task.publish_track(h);
  EXPECT_EQ(g_task.prior_at(from_seconds(1.02)), nullptr);
}

}  // namespace
}  // namespace aca
