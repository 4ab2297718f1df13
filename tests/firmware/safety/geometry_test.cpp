// Segment and capsule distances against a brute-force oracle; the closest human-robot pair,
// approach speed, time to contact and the depth-point distance at hand-checked situations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/segment_distance.hpp"

namespace aca {
namespace {

using Eigen::Vector3d;

// Oracle: d(s) = distance from a1 + s d1 to segment 2 (point-segment, exact) is convex in s.
// Dense sampling picks the best bracket, golden-section search refines it to 1e-13 in s.
double point_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

double oracle_distance(const Vector3d& a1, const Vector3d& b1, const Vector3d& a2,
                       const Vector3d& b2) {
  auto f = [&](double s) { return point_segment(a1 + s * (b1 - a1), a2, b2); };
  constexpr int kSamples = 400;
  int best = 0;
  double best_d = f(0.0);
  for (int i = 1; i <= kSamples; ++i) {
    const double d = f(static_cast<double>(i) / kSamples);
    if (d < best_d) best_d = d, best = i;
  }
  double lo = std::max(0.0, (best - 1.0) / kSamples), hi = std::min(1.0, (best + 1.0) / kSamples);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 80 && hi - lo > 1e-14; ++k) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::min({best_d, f(lo), f(hi), f(0.5 * (lo + hi))});
}

Vector3d random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

TEST(SegmentDistance, MatchesTheOracleOnTenThousandRandomPairs) {
  std::mt19937_64 rng(20261213);
  std::uniform_int_distribution<int> kind(0, 9);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    Vector3d a1 = random_point(rng), b1 = random_point(rng), a2 = random_point(rng),
             b2 = random_point(rng);
    switch (kind(rng)) {  // a share of the hard cases
      case 0:
        b2 = a2 + 0.7 * (b1 - a1);
        break;  // parallel
      case 1:
        b2 = a2 - 1.3 * (b1 - a1);
        break;  // antiparallel
      case 2:
        b1 = a1;
        break;  // first degenerate
      case 3:
        b2 = a2;
        break;  // second degenerate
      case 4:
        a2 = a1 + 0.5 * (b1 - a1);
        b2 = a1 + 2.0 * (b1 - a1);
        break;  // collinear overlap
      case 5:
        b1 = a1 + 1e-10 * (b1 - a1);
        break;  // nearly degenerate
      default:
        break;
    }
    const SegmentClosest c = closest_points(a1, b1, a2, b2);
    const double oracle = oracle_distance(a1, b1, a2, b2);
    // The returned points lie on the segments and realise the returned distance.
    ASSERT_GE(c.s, 0.0);
    ASSERT_LE(c.s, 1.0);
    ASSERT_GE(c.t, 0.0);
    ASSERT_LE(c.t, 1.0);
    ASSERT_NEAR((c.p1_base_m - c.p2_base_m).norm(), c.distance_m, 1e-15);
    worst = std::max(worst, std::abs(c.distance_m - oracle));
    ASSERT_LT(std::abs(c.distance_m - oracle), 1e-9) << "case " << i;
  }
  RecordProperty("worst_error", std::to_string(worst));
}

TEST(SegmentDistance, HandCases) {
  // Crossing perpendicular segments 1 apart in z.
  auto c = closest_points({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1});
  EXPECT_NEAR(c.distance_m, 1.0, 1e-15);
  EXPECT_NEAR(c.s, 0.5, 1e-15);
  EXPECT_NEAR(c.t, 0.5, 1e-15);
  // Parallel, offset along the axis: end to end.
  c = closest_points({0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 1, 0});
  EXPECT_NEAR(c.distance_m, std::sqrt(2.0), 1e-15);
  // Parallel, overlapping: the perpendicular gap.
  c = closest_points({0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0});
  EXPECT_NEAR(c.distance_m, 0.5, 1e-15);
  // Two points.
  c = closest_points({1, 2, 3}, {1, 2, 3}, {1, 2, 5}, {1, 2, 5});
  EXPECT_NEAR(c.distance_m, 2.0, 1e-15);
}

BodyCylinders far_body() {
  BodyCylinders body;
  for (auto& c : body) c = BodyCylinder{{10, 10, 0}, {10, 10, 1}, 0.05};
  return body;
}

TEST(HumanRobotGeometry, ClosestPairNamesCapsuleLinkBoneAndSurfacePoints) {
  ArmCapsules arm{};
  arm[0] = Capsule{{0, 0, 0}, {0, 0, 1}, 0.1};
  arm[1] = Capsule{{0, 0, 1}, {1, 0, 1}, 0.05};  // horizontal at z = 1
  std::array<int, kMaxArmCapsules> links{};
  links[0] = 1;
  links[1] = 3;
  BodyCylinders body = far_body();
  body[7] = BodyCylinder{{0.5, 0.6, 0.0}, {0.5, 0.6, 2.0}, 0.15};  // trunk, vertical at y = 0.6
  const HumanRobotPair p = closest_pair(arm, 2, links, body);
  ASSERT_TRUE(p.valid);
  EXPECT_EQ(p.capsule, 1);
  EXPECT_EQ(p.link, 3);
  EXPECT_EQ(p.bone, 7);
  EXPECT_NEAR(p.distance_m, 0.6 - 0.05 - 0.15, 1e-12);
  EXPECT_NEAR(p.bone_t, 0.5, 1e-12);
  EXPECT_LT((p.p_robot_base_m - Vector3d(0.5, 0.05, 1.0)).norm(), 1e-12);
  EXPECT_LT((p.p_human_base_m - Vector3d(0.5, 0.45, 1.0)).norm(), 1e-12);
  EXPECT_LT((p.n_base - Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(HumanRobotGeometry, ApproachSpeedInterpolatesTheBoneEndsAndIsPositiveWhenClosing) {
  HumanRobotPair p;
  p.valid = true;
  p.bone = 3;  // right forearm: joint 4 (wrist) and its parent 3 (elbow)
  p.bone_t = 0.25;
  p.n_base = Vector3d(0, -1, 0);  // the robot is at -y from the human
  JointPositions v{};
  for (auto& vi : v) vi.setZero();
  v[3] = Vector3d(0, -0.4, 0);  // elbow towards the robot
  v[4] = Vector3d(0, 0.4, 0);   // wrist away
  const Vector3d vp = human_point_velocity(p, v);
  EXPECT_NEAR(vp.y(), 0.75 * -0.4 + 0.25 * 0.4, 1e-15);
  EXPECT_NEAR(approach_speed(p, vp), 0.2, 1e-15);
  EXPECT_NEAR(time_to_contact(0.5, 0.2), 2.5, 1e-15);
  EXPECT_TRUE(std::isinf(time_to_contact(0.5, -0.1)));
  EXPECT_EQ(time_to_contact(-0.01, 0.3), 0.0);
}

TEST(HumanRobotGeometry, CapsuleDistanceIsConservativeForTheCylinder) {
  // A cylinder's flat end facing a capsule: the capsule model reports r less than the true gap.
  const Capsule arm{{0, 0, 1.0}, {1, 0, 1.0}, 0.05};
  const BodyCylinder c{{0.5, 0, 0.0}, {0.5, 0, 0.6}, 0.1};
  const CapsulePair d = capsule_distance(arm, c);
  const double true_gap = 1.0 - 0.6 - 0.05;  // to the flat end
  EXPECT_NEAR(d.distance_m, true_gap - 0.1, 1e-12);
  EXPECT_LE(d.distance_m, true_gap);
}

TEST(HumanRobotGeometry, DepthPointDistance) {
  ArmCapsules arm{};
  arm[0] = Capsule{{0, 0, 0}, {0, 0, 1}, 0.1};
  arm[1] = Capsule{{0, 0, 1}, {1, 0, 1}, 0.05};
  const DepthPointPair d = depth_point_distance(arm, 2, Vector3d(0.8, 0, 1.4));
  ASSERT_TRUE(d.valid);
  EXPECT_EQ(d.capsule, 1);
  EXPECT_NEAR(d.distance_m, 0.35, 1e-12);
  EXPECT_LT((d.p_robot_base_m - Vector3d(0.8, 0, 1.05)).norm(), 1e-12);
}

}  // namespace
}  // namespace aca
