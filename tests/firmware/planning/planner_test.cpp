// Unit pieces of the planners: the Flacco magnitude, case 2's bounding sphere, the limits every
// step respects, and the local-minimum escape.
#include <gtest/gtest.h>

#include <cmath>

#include "cell.hpp"
#include "firmware/planning/flacco.hpp"
#include "firmware/planning/plan_common.hpp"

namespace aca::test {
namespace {

using Eigen::Vector3d;

// The obstacle-velocity term: v(D) + k (v(D) / V_max) max(0, approach).
TEST(Flacco, ObstacleVelocityTermGrowsWithTheApproachOnly) {
  const FlaccoConfig c;
  const double d = 0.15;
  const double v = flacco_repulsive_magnitude(c, d);
  EXPECT_EQ(flacco_repulsive_magnitude(c, d, 0.0), v);   // standing
  EXPECT_EQ(flacco_repulsive_magnitude(c, d, -0.5), v);  // walking away
  EXPECT_NEAR(flacco_repulsive_magnitude(c, d, 0.5), v + 0.5 * v / c.v_max_mps, 1e-12);
  EXPECT_GT(flacco_repulsive_magnitude(c, d, 1.0), flacco_repulsive_magnitude(c, d, 0.5));
  // Deep inside rho the person's approach speed is nearly all added; outside rho nothing is.
  EXPECT_GT(flacco_repulsive_magnitude(c, 0.0, 1.0) - flacco_repulsive_magnitude(c, 0.0), 0.99);
  EXPECT_LT(flacco_repulsive_magnitude(c, 2 * c.rho_m, 1.0), 1e-4);
  FlaccoConfig off = c;
  off.obstacle_velocity_gain = 0.0;
  EXPECT_EQ(flacco_repulsive_magnitude(off, d, 1.0), v);
}

TEST(Flacco, RepulsiveMagnitudeFollowsTheLogisticProfile) {
  const FlaccoConfig c;
  EXPECT_NEAR(flacco_repulsive_magnitude(c, c.rho_m / 2), c.v_max_mps / 2, 1e-12);
  EXPECT_NEAR(flacco_repulsive_magnitude(c, 0.0), c.v_max_mps / (1 + std::exp(-c.alpha)), 1e-12);
  EXPECT_NEAR(flacco_repulsive_magnitude(c, c.rho_m), c.v_max_mps / (1 + std::exp(c.alpha)), 1e-12);
  EXPECT_GT(flacco_repulsive_magnitude(c, 0.1), flacco_repulsive_magnitude(c, 0.2));
  EXPECT_EQ(flacco_repulsive_magnitude(c, -0.1), flacco_repulsive_magnitude(c, 0.0));
}

TEST(BoundingSphere, ContainsTheClosestBoneAndItsReachOverTheHorizon) {
  HumanEstimate h = standing_person({1.0, 0.0, 0.3}, Vector3d(-0.1, 0, 0));
  const int bone = 3;  // right forearm
  const SphereReach reach{0.2, 1.0, 0.6};
  const BoundingSphere s = human_bounding_sphere(h, bone, reach);
  const BodyCylinder& c = h.cylinders[bone];
  // Both bone ends plus radius plus 0.2 m/s (> tracked 0.1) * 0.6 s inside, tight.
  const double grown = 0.2 * 0.6;
  EXPECT_NEAR((c.a_base_m - s.centre_base_m).norm() + c.radius_m + grown, s.radius_m, 1e-12);
  EXPECT_NEAR((c.b_base_m - s.centre_base_m).norm() + c.radius_m + grown, s.radius_m, 1e-12);
  EXPECT_LT((s.velocity_base_mps - Vector3d(-0.1, 0, 0)).norm(), 1e-12);
  // A faster bone grows the sphere by its own speed, up to the cap.
  move_person(h, Vector3d(-0.5, 0, 0), 0.0);
  EXPECT_NEAR(human_bounding_sphere(h, bone, reach).radius_m - s.radius_m, 0.3 * 0.6, 1e-12);
  const SphereReach capped{0.2, 0.3, 0.6};
  EXPECT_NEAR(human_bounding_sphere(h, bone, capped).radius_m - s.radius_m, 0.1 * 0.6, 1e-12);
}

// Every step of a busy scenario (case 2 then case 3 then leaving) stays inside the joint
// velocity limits and v_R_max at every capsule end point.
TEST(Limits, EveryStepRespectsJointSpeedLimitsAndVrMax) {
  for (Strategy strategy : {Strategy::kExpert, Strategy::kFlacco}) {
    Cell cell(strategy);
    HumanEstimate h = standing_person({1.4, 0.0, 0.3}, Vector3d(-0.3, 0, 0));
    for (int i = 0; i < 2000; ++i) {
      const PlanStep s = cell.cycle(&h);
      const JointVector& lim = cell.model().limits().qd_max_radps;
      for (int j = 0; j < kArmJoints; ++j) ASSERT_LE(std::abs(s.qd_radps(j)), lim(j) + 1e-12);
      ASSERT_LE(s.max_point_speed_mps, cell.safety.params.v_r_max_mps + 1e-9);
      ASSERT_LT((s.q_next_rad - cell.last_input().scene.q_rad - s.qd_radps * Cell::kDt).norm(),
                1e-12);
      move_person(h, cell.now_s() < 1.5 ? Vector3d(-0.3, 0, 0) : Vector3d(0.5, 0.2, 0), Cell::kDt);
    }
  }
}

// The target straight behind a static obstacle: the repulsion cancels the attraction, the arm
// stalls, the planner detects the local minimum and escapes tangentially (a re-plan).
// A planner's input for stepping it directly: the cell's arm, person h, the action, a target
// at p with the flange's orientation, no path ahead.
PlanInput direct_input(const Cell& cell, const HumanEstimate& h, AvoidAction action,
                       const Vector3d& target_base_m) {
  PlanInput in = cell.last_input();
  in.scene.q_rad = cell.q();
  in.scene.human = &h;
  in.scene.path_ahead_count = 0;
  in.action = action;
  in.target.p_base_m = target_base_m;
  in.target.r_base = Eigen::Quaterniond(flange_pose(cell.model(), cell.q()).rotation());
  in.dt_s = Cell::kDt;
  return in;
}

TEST(LocalMinimum, StallBehindAnObstacleIsEscapedTangentially) {
  Cell cell(Strategy::kExpert);
  const Vector3d f = cell.flange();
  HumanEstimate h = standing_person({6.0, 6.0, 0.3}, Vector3d::Zero());
  // A thin vertical pole 0.33 m in front of the flange (+x), the target 0.7 m behind it.
  h.cylinders[7] = BodyCylinder{f + Vector3d(0.45, 0, -0.5), f + Vector3d(0.45, 0, 0.5), 0.06};
  PlannerState st;  // a planner of its own, stepped directly
  st.configure(cell.safety, cell.planning);
  PlanInput in = direct_input(cell, h, AvoidAction::kBypassBody, f + Vector3d(1.0, 0, 0));
  bool escaped = false;
  double min_sep = 1e9;
  for (int i = 0; i < 1500 && !escaped; ++i) {
    in.now_s = i * Cell::kDt;
    in.situation = assess(cell.safety, in.scene);
    const Vector3d normal_before = st.last_normal_base;
    const PlanStep s = plan_step(Strategy::kExpert, in, st);
    escaped = s.local_minimum;
    if (escaped) {
      // Tangential: perpendicular to the nearest obstacle normal it was computed from.
      EXPECT_LT(std::abs(st.escape_direction_base.dot(normal_before)), 1e-9);
    }
    min_sep = std::min(min_sep, in.situation.separation_m);
    in.scene.qd_radps = s.qd_radps;
    in.scene.q_rad = s.q_next_rad;
  }
  EXPECT_TRUE(escaped);
  EXPECT_GE(st.replans, 2u) << "entering case 3 and the escape";
  EXPECT_GT(st.escape_direction_base.norm(), 0.99);
  EXPECT_GE(min_sep, cell.safety.params.d_hr_min_m);
}

// KEEP_AWAY is held for its dwell after the person stops coming on (and on and on for one who
// hovers about v_H_danger). Meanwhile the arm works on towards its target, never closer to him
// along the line of the closest pair; before, it stood still until the rule table let it go.
TEST(KeepAway, GoesOnTowardsTheTargetWhileThePersonDoesNotComeOn) {
  Cell cell(Strategy::kExpert);
  const Vector3d f = cell.flange();
  // Standing still 1.2 m to the side of the flange; the target 0.3 m below it, across his line.
  HumanEstimate h = standing_person({f.x(), f.y() + 1.5, 0.3}, Vector3d::Zero());
  PlannerState st;
  st.configure(cell.safety, cell.planning);
  PlanInput in = direct_input(cell, h, AvoidAction::kKeepAway, f + Vector3d(0.0, 0.0, -0.3));
  in.situation = assess(cell.safety, in.scene);
  ASSERT_TRUE(in.situation.pair.valid);
  ASSERT_LE(in.situation.approach_speed_mps, 0.0);
  const double separation_before_m = in.situation.separation_m;
  double min_separation_m = separation_before_m;
  for (int i = 0; i < 250; ++i) {
    in.now_s = i * Cell::kDt;
    in.situation = assess(cell.safety, in.scene);
    const PlanStep s = plan_step(Strategy::kExpert, in, st);
    min_separation_m = std::min(min_separation_m, in.situation.separation_m);
    in.scene.qd_radps = s.qd_radps;
    in.scene.q_rad = s.q_next_rad;
  }
  LinkFrames frames;
  forward_kinematics(cell.model(), in.scene.q_rad, frames);
  const double left_m = (in.target.p_base_m - frames[kFlangeLink].translation()).norm();
  EXPECT_LT(left_m, 0.1) << "of the 0.3 m to the target";
  EXPECT_GE(min_separation_m, separation_before_m - 0.01);
}

}  // namespace
}  // namespace aca::test
