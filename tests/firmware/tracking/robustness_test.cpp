// The tracker never emits NaN and never stops: bad inputs, occlusions, outliers, lost/found.
#include <gtest/gtest.h>

#include <limits>

#include "core/rt_state.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "tests/firmware/tracking/tracker_fixture.hpp"

namespace aca {
namespace {

ACA_RT_STATE HumanTracker g_tracker;

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    pose_ = base_from_kinect(CameraMount{});
    g_tracker.configure(TrackingConfig{}, pose_);
  }
  // Feeds frames [from, to) through `edit` and returns the largest joint error seen after
  // `settle` frames.
  template <typename Edit>
  double run(int from, int to, Edit&& edit, int settle = 0) {
    double worst = 0.0;
    for (int f = from; f < to; ++f) {
      SkeletonMeasurement m = test::walker_measurement(f, rng_);
      edit(f, m);
      g_tracker.update(m);
      const HumanEstimate& e = g_tracker.predict_to(m.time_ns);
      for (int i = 0; i < kJointCount; ++i) {
        EXPECT_TRUE(e.joint_base_m[static_cast<std::size_t>(i)].allFinite());
        if (f - from >= settle && e.tracked)
          worst = std::max(worst, test::joint_error(e, pose_, i, m.time_ns));
      }
    }
    return worst;
  }
  Eigen::MatrixXd covariance() const { return g_tracker.tracker().filter().p(); }

  Eigen::Isometry3d pose_;
  std::mt19937 rng_{11};
};

auto no_edit = [](int, SkeletonMeasurement&) {};

TEST_F(Robustness, TracksTheWalker) {
  EXPECT_LT(run(0, 150, no_edit, 30), 0.06);
  EXPECT_TRUE(test::covariance_is_spd(covariance()));
}

TEST_F(Robustness, RejectsNanAndInf) {
  run(0, 30, no_edit);
  const double worst = run(30, 60, [](int f, SkeletonMeasurement& m) {
    if (f % 3 == 0) m.joint_kinect_m[4].x() = std::numeric_limits<double>::quiet_NaN();
    if (f % 5 == 0) m.joint_kinect_m[0].z() = std::numeric_limits<double>::infinity();
  });
  EXPECT_EQ(g_tracker.tracker().counters().nonfinite_inputs, 10u + 6u);
  EXPECT_LT(worst, 0.08);
  EXPECT_TRUE(test::covariance_is_spd(covariance()));
}

TEST_F(Robustness, WristsOccludedTwoSeconds) {
  run(0, 30, no_edit);
  const double during = run(30, 90, [](int, SkeletonMeasurement& m) {
    m.visible[4] = m.visible[7] = false;  // both wrists
    m.confidence[10] = 0.1f;              // and a low-confidence knee
  });
  EXPECT_TRUE(test::covariance_is_spd(covariance()));
  EXPECT_LT(during, 0.6);  // bounded: the wrist stays on a sphere around the elbow
  const double after = run(90, 120, no_edit, 10);
  EXPECT_LT(after, 0.06);
  EXPECT_TRUE(test::covariance_is_spd(covariance()));
}

TEST_F(Robustness, OneFrameTeleportIsGated) {
  run(0, 40, no_edit);
  const auto gated_before = g_tracker.tracker().counters().gated_joints;
  const double worst =
      run(40, 41, [](int, SkeletonMeasurement& m) { m.joint_kinect_m[4].z() += 1.0; });
  EXPECT_EQ(g_tracker.tracker().counters().gated_joints, gated_before + 1);
  EXPECT_LT(worst, 0.06);
  EXPECT_LT(run(41, 60, no_edit), 0.06);
}

TEST_F(Robustness, PersistentJumpIsReacquired) {
  run(0, 40, no_edit);
  // The right wrist is reported 1 m away from then on (e.g. a wrong association that sticks).
  auto moved = [](int, SkeletonMeasurement& m) { m.joint_kinect_m[4].z() += 1.0; };
  run(40, 60, moved);
  EXPECT_GE(g_tracker.tracker().counters().joint_reinits, 1u);
  const HumanEstimate& e = g_tracker.predict_to(59 * test::kFrameNs);
  Eigen::Vector3d reported = test::walker_pose(to_seconds(59 * test::kFrameNs))[4];
  reported.z() += 1.0;
  EXPECT_LT((e.joint_base_m[4] - pose_ * reported).norm(), 0.1);
  EXPECT_TRUE(test::covariance_is_spd(covariance()));
}

TEST_F(Robustness, LostAndFound) {
  run(0, 30, no_edit);
  run(30, 90, [](int, SkeletonMeasurement& m) { m.person_detected = false; });
  EXPECT_FALSE(g_tracker.predict_to(89 * test::kFrameNs).tracked);
  EXPECT_EQ(g_tracker.tracker().counters().lost, 1u);
  // Found again 1.5 m further along: re-initialised, not dragged from the old place.
  const double worst = run(90, 100, [](int, SkeletonMeasurement& m) {
    for (auto& p : m.joint_kinect_m) p.x() += 1.5;
  });
  EXPECT_EQ(g_tracker.tracker().counters().inits, 2u);
  EXPECT_TRUE(g_tracker.estimate().tracked);
  const HumanEstimate& e = g_tracker.predict_to(99 * test::kFrameNs);
  Eigen::Vector3d head = test::walker_pose(to_seconds(99 * test::kFrameNs))[0];
  head.x() += 1.5;
  EXPECT_LT((e.joint_base_m[0] - pose_ * head).norm(), 0.06);
  (void)worst;
}

TEST_F(Robustness, StaleAndLateFrames) {
  run(0, 30, no_edit);
  SkeletonMeasurement old = test::walker_measurement(10, rng_);
  g_tracker.update(old);
  EXPECT_EQ(g_tracker.tracker().counters().stale_inputs, 1u);
  // Every other frame dropped: dt doubles, the estimate stays good.
  const double worst = run(30, 90, [](int f, SkeletonMeasurement& m) {
    if (f % 2 == 1) m.person_detected = false;
  });
  EXPECT_LT(worst, 0.08);
}

TEST_F(Robustness, PredictionWithinHalfSecondIsBounded) {
  run(0, 60, no_edit);
  const TimeNs t0 = 59 * test::kFrameNs;
  for (double ahead : {0.0, 0.1, 0.3, 0.5}) {
    const TimeNs t = t0 + from_seconds(ahead);
    const HumanEstimate& e = g_tracker.predict_to(t);
    EXPECT_TRUE(e.tracked);
    // The head; predictions damp the rates (predict_decay_s = T): behind a steady walker by
    // v (tau - T (1 - exp(-tau / T))) by design (docs/tracking.md).
    const double decay = TrackingConfig{}.predict_decay_s;
    const double lag = decay > 0 ? 0.8 * (ahead - decay * -std::expm1(-ahead / decay)) : 0.0;
    EXPECT_LT(test::joint_error(e, pose_, 0, t), 0.05 + 0.2 * ahead + lag) << ahead;
    for (const auto& c : e.joint_cov_base_m2) EXPECT_GT(c.trace(), 0.0);
    for (const BodyCylinder& cyl : e.cylinders) {
      EXPECT_GT(cyl.radius_m, 0.03);
      EXPECT_LT(cyl.radius_m, 0.22);
    }
  }
}

TEST_F(Robustness, NoHeapDuringSteps) {
  run(0, 5, no_edit);
  std::vector<SkeletonMeasurement> frames;
  for (int f = 5; f < 305; ++f) frames.push_back(test::walker_measurement(f, rng_));
  for (int f = 0; f < 300; f += 7) frames[static_cast<std::size_t>(f)].visible[3] = false;
  const std::uint64_t before = memory::counted_allocations();
  memory::arm_allocation_counter();
  for (const SkeletonMeasurement& m : frames) {
    g_tracker.update(m);
    for (int c = 0; c < 8; ++c) g_tracker.predict_to(m.time_ns + c * 4 * kNsPerMs);
  }
  memory::disarm_allocation_counter();
  EXPECT_EQ(memory::counted_allocations() - before, 0u);
  EXPECT_EQ(g_tracker.tracker().counters().updates, 304u);
}

}  // namespace
}  // namespace aca
