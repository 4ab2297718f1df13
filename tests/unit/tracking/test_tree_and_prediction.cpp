// The tracker's hip-rooted joint tree is the paper's tree re-rooted, and its damped prediction
// (TrackingConfig::predict_decay_s) extrapolates as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "firmware/common/rt_state.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "tests/unit/tracking/synthetic_skeleton.hpp"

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

TEST(Prediction, VelocityDecaysWithTheConfiguredTimeConstant) {
  // Constant rates: v tau. Decaying: v T (1 - exp(-tau / T)); 3 s of tracking settle v to 1 m/s.
  EXPECT_NEAR(predicted_advance(0.0, 0.3), 0.3, 0.01);
  const double decay = 0.2;
  EXPECT_NEAR(predicted_advance(decay, 0.3), decay * (1 - std::exp(-0.3 / decay)), 0.01);
  EXPECT_NEAR(g_tracker.estimate().velocity_base_mps[0].x(), std::exp(-0.3 / decay), 0.02);
}

}  // namespace
}  // namespace aca::tracking
