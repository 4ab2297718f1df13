// The ISO/TS 15066 protective separation distance, the stopping time, the separation guard and
// the situation assessment.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/robot/capsules.hpp"
#include "firmware/safety/separation_guard.hpp"
#include "firmware/safety/situation.hpp"

namespace aca {
namespace {

using Eigen::Vector3d;

const RobotModel& model() {
  static const RobotModel m{RobotConfig{}};
  return m;
}

TEST(ProtectiveSeparation, SumsTheIsoTermsFromTheirDefinitions) {
  SeparationConfig c;
  const double t_stop = 0.2, v_r = 1.0, sigma = 0.01;
  const ProtectiveSeparation p = protective_separation(c, 0.4, v_r, t_stop, sigma);
  const double t_r = c.cycle_s + c.sensor_latency_s;
  EXPECT_DOUBLE_EQ(p.t_react_s, t_r);
  EXPECT_DOUBLE_EQ(p.s_h_m, 1.6 * (t_r + t_stop));
  EXPECT_DOUBLE_EQ(p.s_r_m, v_r * t_r);
  EXPECT_DOUBLE_EQ(p.s_s_m, 0.5 * v_r * t_stop);
  EXPECT_DOUBLE_EQ(p.z_d_m, 0.03);  // 3 sigma beats the 2 cm floor
  EXPECT_DOUBLE_EQ(p.total_m, p.s_h_m + p.s_r_m + p.s_s_m + c.intrusion_c_m + 0.03 + c.z_r_m);
  c.use_tracked_human_speed = true;
  EXPECT_DOUBLE_EQ(protective_separation(c, 0.4, v_r, t_stop, sigma).v_h_mps, 0.4);
  EXPECT_DOUBLE_EQ(protective_separation(c, 0.1, v_r, t_stop, sigma).v_h_mps,
                   c.min_human_speed_mps);
  EXPECT_DOUBLE_EQ(protective_separation(c, 0.4, -1.0, t_stop, 0.0).s_r_m, 0.0);
}

TEST(ProtectiveSeparation, StoppingTimeIsTheSlowestJointAtItsDecelerationLimit) {
  const JointLimits lim;
  JointVector qd = JointVector::Zero();
  qd(1) = 2.0;   // 2 / 10 = 0.2 s
  qd(5) = -4.5;  // 4.5 / 30 = 0.15 s
  EXPECT_DOUBLE_EQ(stopping_time_s(lim, qd), 0.2);
  EXPECT_DOUBLE_EQ(stopping_time_s(lim, JointVector::Zero()), 0.0);
}

// At q = 0 the forearm is horizontal along +x and ends at the wrist centre (0.8, 0, 0.97) with
// radius 0.07; the flange capsule hangs below it (z 0.97 -> 0.72, radius 0.06). A vertical trunk
// (radius 0.16) `gap` metres in front of the wrist.
BodyCylinders trunk_in_front(double gap) {
  const Vector3d x(0.8 + 0.07 + gap + 0.16, 0, 0.97);
  BodyCylinders body;
  for (auto& c : body) c = BodyCylinder{{9, 9, 0}, {9, 9, 1}, 0.05};
  body[7] = BodyCylinder{x - Vector3d(0, 0, 0.4), x + Vector3d(0, 0, 0.4), 0.16};
  return body;
}

// Z_d's sigma is the governing bone's: a joint the filter has lost elsewhere on the body does not
// count.
TEST(ProtectiveSeparation, SigmaIsTheGoverningBonesWorstJoint) {
  std::array<Eigen::Matrix3d, kJointCount> cov;
  for (auto& c : cov) c = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
  cov[static_cast<std::size_t>(index(Joint::kLeftFoot))] = Eigen::Matrix3d::Identity() * 0.25;
  cov[static_cast<std::size_t>(index(Joint::kRightElbow))](2, 2) = 0.05 * 0.05;
  const int right_upper_arm = index(Joint::kRightElbow) - 1;  // shoulder -> elbow
  EXPECT_NEAR(bone_sigma_m(cov, right_upper_arm), 0.05, 1e-12);
  const int left_shin = index(Joint::kLeftFoot) - 1;  // knee -> foot
  EXPECT_NEAR(bone_sigma_m(cov, left_shin), 0.5, 1e-12);
}

// A joint-2 step that swings the flange forward (+x, towards trunk_in_front) at ~0.8 m/s.
JointVector forward_swing() {
  Jacobian6 j;
  flange_jacobian(model(), JointVector::Zero(), j);
  JointVector qd = JointVector::Zero();
  qd(1) = std::copysign(1.0, j(0, 1));
  return qd;
}

TEST(SeparationGuard, ScalesAStepTowardsTheHumanAndPassesARetreat) {
  const JointVector q = JointVector::Zero();
  const BodyCylinders body = trunk_in_front(0.25);
  HumanObstacle h;
  h.present = true;
  h.cylinders = &body;
  h.max_speed_mps = 0.5;
  const double d0 = arm_separation(model(), q, h);
  ASSERT_NEAR(d0, 0.25, 1e-9);
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const GuardResult towards = guard_step(model(), q, q + qd * dt, qd, h, 0.2, 0.07);
  EXPECT_TRUE(towards.limited);
  EXPECT_LT(towards.scale, 1.0);
  // What goes out keeps the grown margin, or does not reduce the separation.
  EXPECT_TRUE(towards.margin_next_m >= 0.2 ||
              arm_separation(model(), towards.q_next_rad, h) >= d0 - 1e-12);
  const GuardResult away = guard_step(model(), q, q - qd * dt, -qd, h, 0.2, 0.07);
  EXPECT_FALSE(away.limited);
  EXPECT_DOUBLE_EQ(away.scale, 1.0);
  // Far away: unchanged.
  const BodyCylinders far = trunk_in_front(2.0);
  h.cylinders = &far;
  EXPECT_FALSE(guard_step(model(), q, q + qd * dt, qd, h, 0.2, 0.07).limited);
}

// Nobody knows how fast an untracked person moves: the same point that a static tracked person's
// depth point lets the arm approach holds it back when it is someone untracked (1.6 m/s).
TEST(SeparationGuard, AnUntrackedPersonsPointGrowsAtTheWorstCaseSpeed) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const Vector3d point = flange_pose(model(), q).translation() + Vector3d(0.07 + 0.45, 0, 0);
  HumanObstacle tracked;
  tracked.present = tracked.has_depth_point = true;
  tracked.depth_point_base_m = point;
  const double d0 = arm_separation(model(), q, tracked);
  ASSERT_GT(d0, 0.35);
  ASSERT_LT(d0, 0.5);
  EXPECT_FALSE(guard_step(model(), q, q + qd * dt, qd, tracked, 0.2, 0.07).limited);
  HumanObstacle untracked;
  untracked.present = untracked.has_untracked_point = true;
  untracked.untracked_point_base_m = point;
  untracked.untracked_speed_mps = 1.6;
  EXPECT_DOUBLE_EQ(arm_separation(model(), q, untracked), d0);
  const GuardResult g = guard_step(model(), q, q + qd * dt, qd, untracked, 0.2, 0.07);
  EXPECT_TRUE(g.limited);
  EXPECT_LT(g.scale, 1.0);
  // Moving away from him is still allowed.
  EXPECT_FALSE(guard_step(model(), q, q - qd * dt, -qd, untracked, 0.2, 0.07).limited);
}

// The tracked cylinders may be off the true body by Z_d: the guard keeps that much more.
TEST(SeparationGuard, KeepsTheTrackedPersonsPositionUncertaintyToo) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const BodyCylinders body = trunk_in_front(0.4);
  HumanObstacle h;
  h.present = true;
  h.cylinders = &body;
  EXPECT_FALSE(guard_step(model(), q, q + qd * dt, qd, h, 0.2, 0.07).limited);
  h.position_uncertainty_m = 0.2;
  EXPECT_TRUE(guard_step(model(), q, q + qd * dt, qd, h, 0.2, 0.07).limited);
}

// An untracked person alone makes the scene occupied; his point governs when nearest, and the
// guard gets him at the configured worst-case speed; the tracking error reaches the guard.
TEST(Situation, AnUntrackedPersonCountsAtTheWorstCaseSpeed) {
  const JointVector q = JointVector::Zero();
  const Vector3d f = flange_pose(model(), q).translation();
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.has_untracked_point = true;
  in.untracked_point_base_m = f + Vector3d(0, 0, -0.05 - 0.06 - 0.15);  // below the flange
  SafetyConfig config;
  config.separation.human_speed_mps = 1.7;
  Situation s = assess(config, in);
  EXPECT_TRUE(s.present);
  EXPECT_TRUE(s.untracked.valid);
  EXPECT_NEAR(s.separation_m, 0.15, 1e-6);
  EXPECT_TRUE(s.obstacle.has_untracked_point);
  EXPECT_DOUBLE_EQ(s.obstacle.untracked_speed_mps, 1.7);
  EXPECT_EQ(s.obstacle.cylinders, nullptr);
  // With a tracked person farther away, the untracked point still governs.
  HumanEstimate h;
  h.tracked = true;
  h.cylinders = trunk_in_front(0.4);
  for (auto& c : h.joint_cov_base_m2) c = 0.05 * 0.05 * Eigen::Matrix3d::Identity();
  in.human = &h;
  s = assess(config, in);
  EXPECT_NEAR(s.separation_m, 0.15, 1e-6);
  // One sigma of the governing bone for the guard, three in S_p.
  EXPECT_NEAR(s.obstacle.position_uncertainty_m, 0.05, 1e-9);
  EXPECT_NEAR(s.protective.z_d_m, config.separation.z_d_sigma * 0.05, 1e-9);
  // A well-tracked person: still the depth noise.
  for (auto& c : h.joint_cov_base_m2) c = 1e-6 * Eigen::Matrix3d::Identity();
  EXPECT_DOUBLE_EQ(assess(config, in).obstacle.position_uncertainty_m, config.separation.z_d_min_m);
}

TEST(Situation, TheSmallerOfSkeletonAndDepthPointGovernsAndThePathIsImpeded) {
  const JointVector q = JointVector::Zero();
  HumanEstimate h;
  h.tracked = true;
  h.cylinders = trunk_in_front(0.4);
  for (auto& v : h.velocity_base_mps) v = Vector3d(-0.3, 0, 0);  // towards the robot (-x)
  for (auto& c : h.joint_cov_base_m2) c = 1e-4 * Eigen::Matrix3d::Identity();
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.human = &h;
  const Vector3d f = flange_pose(model(), q).translation();
  in.path_ahead_count = 2;
  in.path_ahead_base_m[0] = f;
  in.path_ahead_base_m[1] = f + Vector3d(0.5, 0, 0);  // straight into the trunk
  const SafetyConfig config;
  Situation s = assess(config, in);
  EXPECT_TRUE(s.present);
  EXPECT_NEAR(s.separation_m, 0.4, 1e-9);
  EXPECT_NEAR(s.approach_speed_mps, 0.3, 0.05);
  EXPECT_NEAR(s.time_to_contact_s, s.separation_m / s.approach_speed_mps, 1e-9);
  EXPECT_TRUE(s.impedes_path);
  EXPECT_GT(s.protective.total_m, 0.0);
  // A depth point 0.1 m from the flange: it governs.
  in.has_depth_point = true;
  in.depth_point_base_m = f + Vector3d(0, 0, -0.05 - 0.06 - 0.1);  // below the flange capsule
  s = assess(config, in);
  EXPECT_NEAR(s.separation_m, 0.1, 1e-6);
  const SituationFacts facts = s.facts(false, true);
  EXPECT_EQ(facts.separation_m, s.separation_m);
  EXPECT_TRUE(facts.impedes_path);
  // Nobody.
  in.human = nullptr;
  in.has_depth_point = false;
  EXPECT_FALSE(assess(config, in).present);
}

}  // namespace
}  // namespace aca
