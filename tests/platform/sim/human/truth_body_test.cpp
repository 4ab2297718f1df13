// The cell's own body (truth_body.hpp) is not the controller's: it has hands past the wrists,
// a crown above the head joint, feet forward of the ankles, each person's stature and girth.
#include <gtest/gtest.h>

#include <algorithm>

#include "firmware/safety/segment_distance.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/sim/human/scripted_human.hpp"
#include "platform/sim/human/truth_body.hpp"

namespace aca::sim {
namespace {

HumanTruth standing(double stature_m, double girth) {
  ScriptedHumanSpec spec;
  spec.start_base_m = {2.0, 0.0};
  spec.height_m = stature_m;
  HumanTruth t = ScriptedHuman(spec).at(0.0);
  t.build = HumanBuild{stature_m, girth};
  return t;
}

// The farthest any part reaches along `dir` from `origin`.
double reach_along(const TruthBody& body, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir) {
  double best = -1e9;
  for (const Capsule& c : body) {
    best = std::max({best, (c.a_base_m - origin).dot(dir) + c.radius_m,
                     (c.b_base_m - origin).dot(dir) + c.radius_m});
  }
  return best;
}

const Eigen::Vector3d& joint(const HumanTruth& t, Joint j) {
  return t.joint_base_m[static_cast<std::size_t>(index(j))];
}

TEST(TruthBody, HasTheCrownTheHandsAndTheFeetTheSkeletonLacks) {
  const HumanTruth t = standing(1.75, 1.0);
  TruthBody body;
  truth_body(t, body);
  // Crown: chin to crown is 0.130 H around the head joint.
  EXPECT_NEAR(reach_along(body, joint(t, Joint::kHead), Eigen::Vector3d::UnitZ()),
              0.5 * 0.130 * 1.75, 0.005);
  // Hands: 0.108 H past the wrist along the forearm (standing: straight down), fingertip
  // included.
  const Capsule& right_hand = body[7];  // head, neck, 3 trunk, right upper arm, forearm, hand
  EXPECT_EQ(right_hand.a_base_m, joint(t, Joint::kRightWrist));
  EXPECT_NEAR((right_hand.b_base_m - right_hand.a_base_m).norm() + right_hand.radius_m,
              0.108 * 1.75, 1e-9);
  EXPECT_LT(right_hand.b_base_m.z(), right_hand.a_base_m.z());
  // Feet forward of the ankles (the person faces +x), on the floor.
  const double toe = reach_along(body, joint(t, Joint::kRightFoot), Eigen::Vector3d::UnitX());
  EXPECT_GT(toe, 0.08);
  EXPECT_LT(toe, 0.152 * 1.75);
  EXPECT_NEAR(reach_along(body, Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ()), 0.0, 0.01);
}

TEST(TruthBody, ScalesWithStatureAndGirth) {
  TruthBody small, tall, heavy;
  truth_body(standing(1.5, 1.0), small);
  truth_body(standing(2.0, 1.0), tall);
  truth_body(standing(2.0, 1.25), heavy);
  const double top_small = reach_along(small, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const double top_tall = reach_along(tall, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(top_tall / top_small, 2.0 / 1.5, 0.02);
  for (std::size_t i = 0; i < tall.size(); ++i) {
    EXPECT_GE(heavy[i].radius_m, tall[i].radius_m) << i;  // the head and hands keep their size
  }
  EXPECT_NEAR(heavy[3].radius_m / tall[3].radius_m, 1.25, 1e-9);  // a chest capsule
}

TEST(TruthBody, GirthIsDrawnPerPersonFromTheSeed) {
  EXPECT_EQ(draw_girth(5, 0), draw_girth(5, 0));
  EXPECT_NE(draw_girth(5, 0), draw_girth(5, 1));
  EXPECT_NE(draw_girth(5, 0), draw_girth(6, 0));
  for (std::uint64_t seed = 1; seed < 200; ++seed) {
    const double g = draw_girth(seed, static_cast<int>(seed % 3));
    EXPECT_GE(g, 0.85);
    EXPECT_LE(g, 1.25);
  }
}

// The controller's forearm cylinder goes on past the wrist by a hand: the tip of the cell's
// hand lies within the controller's capsule (as a capsule: its axis plus radius, and a little).
TEST(TruthBody, TheControllersForearmCoversTheHand) {
  const HumanTruth t = standing(1.75, 1.0);
  TruthBody body;
  truth_body(t, body);
  std::array<BodyCylinder, kBoneCount> controller;
  body_cylinders(t.joint_base_m, controller);
  const BodyCylinder& forearm = controller[static_cast<std::size_t>(index(Joint::kRightWrist) - 1)];
  const Capsule& hand = body[7];  // head, neck, 3 trunk, right upper arm, forearm, hand
  const double u = closest_parameter(forearm.a_base_m, forearm.b_base_m, hand.b_base_m);
  const Eigen::Vector3d on_axis = forearm.a_base_m + u * (forearm.b_base_m - forearm.a_base_m);
  const double tip_gap = (hand.b_base_m - on_axis).norm() - forearm.radius_m;
  EXPECT_LT(tip_gap, 0.01);
  EXPECT_LT((hand.b_base_m - joint(t, Joint::kRightWrist)).norm(), 0.2);
}

}  // namespace
}  // namespace aca::sim
