// The tracker's hip-rooted joint tree is the paper's tree re-rooted, and its damped prediction
// (TrackingConfig::predict_decay_s) extrapolates as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "core/rt_state.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "tests/firmware/tracking/synthetic_skeleton.hpp"
#include "tests/firmware/tracking/tracker_fixture.hpp"

namespace aca::tracking {
namespace {

ACA_RT_STATE HumanTracker g_tracker;

using Edge = std::pair<int, int>;
Edge edge(int a, int b) {
  return {std::min(a, b), std::max(a, b)};
}

TEST(HipRootedTree, SameBonesAndLimbsAsTheSkeleton) {
  std::set<Edge> skeleton, rerooted;
  for (int i = 1; i < kJointCount; ++i)
    skeleton.insert(edge(i, kJointParent[static_cast<std::size_t>(i)]));
  std::set<int> seen;
  for (int k = 0; k < kJointCount; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const int j = HipRootedTree::kSkeletonJoint[sk];
    seen.insert(j);
    EXPECT_EQ(HipRootedTree::kLimb[sk], kSkeletonLimb[static_cast<std::size_t>(j)]) << k;
    if (k == 0) continue;
    const int parent =
        HipRootedTree::kSkeletonJoint[static_cast<std::size_t>(HipRootedTree::kParent[sk])];
    rerooted.insert(edge(j, parent));
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kJointCount));  // a permutation
  EXPECT_EQ(HipRootedTree::kSkeletonJoint[0], index(Joint::kHipCenter));
  EXPECT_EQ(rerooted, skeleton);
}

// A rigid body translating at 1 m/s along x, measured without noise at 30 Hz.
SkeletonMeasurement translating(int frame) {
  const double t = frame / 30.0;
  const auto pose = test::walker_pose(0.0, 0.0);
  SkeletonMeasurement m;
  m.time_ns = from_seconds(t);
  m.person_detected = true;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    m.joint_kinect_m[i] = pose[i] + Eigen::Vector3d(t, 0, 0);
    m.visible[i] = true;
    m.confidence[i] = 1.0f;
  }
  return m;
}

double predicted_advance(double decay_s, double tau_s) {
  TrackingConfig config;
  config.predict_decay_s = decay_s;
  g_tracker.configure(config, Eigen::Isometry3d::Identity());
  SkeletonMeasurement m;
  for (int f = 0; f < 90; ++f) {
    m = translating(f);
    g_tracker.update(m);
  }
  const double x_now = g_tracker.predict_to(m.time_ns).joint_base_m[0].x();
  return g_tracker.predict_to(m.time_ns + from_seconds(tau_s)).joint_base_m[0].x() - x_now;
}

TEST(Prediction, PositionDecaysWithTheConfiguredTimeConstantButNotTheVelocity) {
  // Constant rates: v tau. Decaying: v T (1 - exp(-tau / T)); 3 s of tracking settle v to 1 m/s.
  EXPECT_NEAR(predicted_advance(0.0, 0.3), 0.3, 0.01);
  const double decay = 0.2;
  EXPECT_NEAR(predicted_advance(decay, 0.3), decay * (1 - std::exp(-0.3 / decay)), 0.01);
  // The velocity handed out is the filter's own (unbiased under its constant-rate model), not
  // the derivative of the damped position, which would read exp(-0.3 / 0.2) = 0.22 m/s here
  // (issue 14: the guard's v_h).
  EXPECT_NEAR(g_tracker.estimate().velocity_base_mps[0].x(), 1.0, 0.02);
}

// The loop's three-cycle update ends in exactly the state of update(); until the prior's moments
// the filter holds the posterior unchanged, then the prior; the estimate in between is finite,
// tracked and at most one frame's motion from the final one.
ACA_RT_STATE HumanTracker g_split;
ACA_RT_STATE SkeletonTracker15::Cov g_posterior_p;

TEST(SplitUpdate, BeginThenTwoContinuesEqualUpdate) {
  const TrackingConfig config;
  g_tracker.configure(config, Eigen::Isometry3d::Identity());
  g_split.configure(config, Eigen::Isometry3d::Identity());
  std::mt19937 rng_a(9), rng_b(9);
  for (int f = 0; f < 60; ++f) {
    const SkeletonMeasurement m = test::walker_measurement(f, rng_a);
    const SkeletonTracker15::State posterior_x = g_split.tracker().filter().x();
    g_posterior_p = g_split.tracker().filter().p();
    g_tracker.update(m);
    g_split.begin_update(test::walker_measurement(f, rng_b));
    EXPECT_EQ(g_split.tracker().update_pending(), f > 0) << f;  // frame 0 initialises at once
    if (f > 0) {
      EXPECT_EQ(g_split.tracker().filter().x(), posterior_x) << f;
      EXPECT_EQ(g_split.tracker().filter().p(), g_posterior_p) << f;
      EXPECT_LT(g_split.tracker().posterior_time(), m.time_ns) << f;
    }
    g_split.continue_update();
    EXPECT_EQ(g_split.tracker().update_pending(), f > 0) << f;
    const HumanEstimate& prior = g_split.predict_to(m.time_ns + 4'000'000);
    ASSERT_TRUE(prior.tracked);
    const Eigen::Vector3d prior_hip = prior.joint_base_m[8];
    ASSERT_TRUE(prior_hip.allFinite());
    EXPECT_EQ(g_split.tracker().posterior_time(), m.time_ns) << f;
    g_split.continue_update();
    EXPECT_FALSE(g_split.tracker().update_pending());
    if (f > 0) {
      const Eigen::Vector3d post_hip = g_split.predict_to(m.time_ns + 4'000'000).joint_base_m[8];
      EXPECT_LT((post_hip - prior_hip).norm(), 0.05) << f;
    }
    ASSERT_EQ(g_split.tracker().filter().x(), g_tracker.tracker().filter().x()) << f;
    ASSERT_EQ(g_split.tracker().filter().p(), g_tracker.tracker().filter().p()) << f;
  }
  // A measurement that arrives while one is pending finishes it first.
  g_split.begin_update(test::walker_measurement(60, rng_b));
  g_split.begin_update(test::walker_measurement(61, rng_b));
  g_split.finish_update();
  g_tracker.update(test::walker_measurement(60, rng_a));
  g_tracker.update(test::walker_measurement(61, rng_a));
  EXPECT_EQ(g_split.tracker().filter().x(), g_tracker.tracker().filter().x());
}

// A frame the loop's schedule skips (a newer one replaced it, docs/tracking.md "Two tracks") is
// no sensor dropout for the confirmation count; a real dropout, or a skipped frame without the
// person, still restarts it. The filter itself never sees the skipped frame.
int consecutive_after_gap(bool skip, bool skipped_has_person) {
  const TrackingConfig config;
  g_split.configure(config, Eigen::Isometry3d::Identity());
  std::mt19937 rng(5);
  for (int f = 0; f < 8; ++f) g_split.update(test::walker_measurement(f, rng));
  SkeletonMeasurement skipped = test::walker_measurement(8, rng);
  skipped.person_detected = skipped_has_person;
  const SkeletonTracker15::State before = g_split.tracker().filter().x();
  if (skip) g_split.skip_update(skipped);
  EXPECT_EQ(g_split.tracker().filter().x(), before);
  EXPECT_LT(g_split.tracker().posterior_time(), skipped.time_ns);
  g_split.update(test::walker_measurement(9, rng));
  return g_split.tracker().consecutive_updates();
}

TEST(SkipUpdate, ASkippedFrameIsNoDropoutForTheConfirmationCount) {
  EXPECT_EQ(consecutive_after_gap(true, true), 8);   // frames 1-7 and 9 after the init at 0
  EXPECT_EQ(consecutive_after_gap(false, true), 1);  // 67 ms without a frame: a dropout
  EXPECT_EQ(consecutive_after_gap(true, false), 1);  // the skipped frame saw nobody
}

}  // namespace
}  // namespace aca::tracking
