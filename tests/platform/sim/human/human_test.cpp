#include <gtest/gtest.h>

#include <algorithm>

#include "platform/sim/human/recorded_human.hpp"
#include "platform/sim/human/scripted_human.hpp"
#include "tests/support/paths.hpp"

namespace aca::sim {
namespace {

ScriptedHumanSpec walk_and_pause() {
  ScriptedHumanSpec spec;
  spec.start_base_m = {3.0, 0.0};
  spec.enter_s = 1.0;
  spec.leave_s = 20.0;
  spec.waypoints.push_back({{1.0, 0.0}, 1.0, 2.0});   // 2 m at 1 m/s, then 2 s still
  spec.waypoints.push_back({{1.0, 1.5}, 0.15, 0.0});  // slow sideways
  return spec;
}

Eigen::Vector3d hip(const HumanTruth& h) {
  return h.joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))];
}

TEST(ScriptedHuman, PresentOnlyBetweenEnterAndLeave) {
  const ScriptedHuman h(walk_and_pause());
  EXPECT_FALSE(h.at(0.5).present);
  EXPECT_TRUE(h.at(1.0).present);
  EXPECT_TRUE(h.at(19.9).present);
  EXPECT_FALSE(h.at(20.0).present);
}

TEST(ScriptedHuman, WalksTheWaypointsAtTheirSpeeds) {
  const ScriptedHuman h(walk_and_pause());
  EXPECT_NEAR(hip(h.at(2.0)).x(), 2.0, 1e-9);  // 1 s after entering at 1 m/s
  EXPECT_NEAR(hip(h.at(2.0)).y(), 0.0, 1e-9);
  EXPECT_NEAR(h.at(2.0).velocity_base_mps[8].x(), -1.0, 1e-6);
  EXPECT_NEAR(hip(h.at(4.0)).x(), 1.0, 1e-9);  // arrived at 3 s, pausing until 5 s
  EXPECT_NEAR(h.at(4.0).velocity_base_mps[8].norm(), 0.0, 1e-9);
  EXPECT_NEAR(hip(h.at(7.0)).y(), 0.3, 1e-9);  // 2 s of the slow leg
  EXPECT_NEAR(h.at(7.0).velocity_base_mps[8].y(), 0.15, 1e-6);
}

// Turning round to walk back takes half a second, not one instant: the wrists (which swing
// 0.4 m round the body in a 180 degree turn) never move at more than a few m/s.
TEST(ScriptedHuman, TurnsTowardsTheNextLegOverHalfASecond) {
  ScriptedHumanSpec spec;
  spec.start_base_m = {3.0, 0.0};
  spec.waypoints.push_back({{1.0, 0.0}, 1.0, 0.0});  // arrives at 2 s, turns back at once
  spec.waypoints.push_back({{3.0, 0.0}, 1.0, 0.0});
  const ScriptedHuman h(spec);
  const auto wrist = static_cast<std::size_t>(index(Joint::kRightWrist));
  // Facing -x before the turn (right wrist on +y), +x after it (right wrist on -y).
  EXPECT_GT(h.at(1.9).joint_base_m[wrist].y(), 0.15);
  EXPECT_LT(h.at(2.6).joint_base_m[wrist].y(), -0.15);
  EXPECT_GT(h.at(2.25).joint_base_m[wrist].y(), -0.15);  // half-way through the turn
  EXPECT_LT(h.at(2.25).joint_base_m[wrist].y(), 0.15);
  double fastest = 0.0;
  for (double t = 1.8; t < 2.8; t += 0.005) {
    fastest = std::max(fastest, h.at(t).velocity_base_mps[wrist].norm());
  }
  EXPECT_LT(fastest, 3.0);
}

TEST(ScriptedHuman, StandsUprightWithPlausibleProportions) {
  const HumanTruth t = ScriptedHuman(walk_and_pause()).at(4.0);
  const auto& j = t.joint_base_m;
  EXPECT_NEAR(j[0].z(), 1.62, 0.01);              // head
  EXPECT_LT(j[11].z(), 0.15);                     // feet near the floor
  EXPECT_NEAR((j[2] - j[5]).norm(), 0.38, 0.02);  // shoulder width
  for (int i = 1; i < kJointCount; ++i) {         // every bone 0.1-0.5 m
    const double bone = (j[static_cast<std::size_t>(i)] -
                         j[static_cast<std::size_t>(kJointParent[static_cast<std::size_t>(i)])])
                            .norm();
    EXPECT_GT(bone, 0.09) << i;
    EXPECT_LT(bone, 0.5) << i;
  }
}

TEST(ScriptedHuman, ReachMovesTheWristToTheTarget) {
  ScriptedHumanSpec spec = walk_and_pause();
  spec.reaches.push_back({3.0, 1.5, Eigen::Vector3d(0.6, -0.2, 1.2), true});  // holds 3.5-4 s
  const ScriptedHuman h(spec);
  const Eigen::Vector3d shoulder = h.at(3.75).joint_base_m[2];
  const Eigen::Vector3d wrist = h.at(3.75).joint_base_m[4];
  const Eigen::Vector3d to_target = Eigen::Vector3d(0.6, -0.2, 1.2) - shoulder;
  EXPECT_GT((wrist - shoulder).normalized().dot(to_target.normalized()), 0.999);
  EXPECT_NEAR(h.at(2.5).joint_base_m[4].z(), 0.84, 0.05);  // before the reach: arm down
}

TEST(RecordedHuman, ReplaysCmuWalkPlacedOnTheFloor) {
  RecordedHumanSpec spec;
  spec.format = RecordingFormat::kBvh;
  spec.file = test::shared_dir() + "/data/mocap/cmu/35_01.bvh";
  spec.position_base_m = {2.0, -1.0};
  RecordedHuman h;
  std::string error;
  ASSERT_TRUE(h.load(spec, error)) << error;
  const HumanTruth first = h.at(0.0);
  ASSERT_TRUE(first.present);
  EXPECT_NEAR(hip(first).x(), 2.0, 1e-9);
  EXPECT_NEAR(hip(first).y(), -1.0, 1e-9);
  EXPECT_NEAR(std::min(first.joint_base_m[11].z(), first.joint_base_m[14].z()), 0.07, 1e-9);
  EXPECT_GT(first.joint_base_m[0].z(), 1.4);  // head up: the axes are mapped right
  // A walk: the hip travels at a walking pace.
  const double speed = h.at(1.0).velocity_base_mps[8].head<2>().norm();
  EXPECT_GT(speed, 0.5);
  EXPECT_LT(speed, 2.5);
  EXPECT_FALSE(h.at(h.duration_s() + 0.1).present);  // not looping: it leaves
}

TEST(RecordedHuman, BadFileIsAnError) {
  RecordedHumanSpec spec;
  spec.format = RecordingFormat::kCad60;
  spec.file = "/nonexistent/file.txt";
  RecordedHuman h;
  std::string error;
  EXPECT_FALSE(h.load(spec, error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace aca::sim
