// The ISO/TS 15066 protective separation distance, the stopping time, the separation guard and
// the situation assessment.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>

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

const SeparationConfig& sep() {
  static const SeparationConfig c;
  return c;
}

// --- ISO/TS 15066 5.5.4.2, term by term -------------------------------------------------------

TEST(ProtectiveSeparation, ReactionTimeIsLatencyPerceptionCyclesAndBus) {
  SeparationConfig c;
  c.sensor_latency_s = 0.146;
  c.perception_s = 0.033;
  c.reaction_cycles = 2;
  c.cycle_s = 0.004;
  c.bus_s = 0.001;
  EXPECT_DOUBLE_EQ(reaction_time_s(c), 0.146 + 0.033 + 2 * 0.004 + 0.001);
  c.cycle_s = 0.002;  // the loop's period, derived by safety_config()
  EXPECT_DOUBLE_EQ(reaction_time_s(c), 0.146 + 0.033 + 2 * 0.002 + 0.001);
}

TEST(ProtectiveSeparation, StoppingTimeIsTheSlowestJointAtTheQuickStopDeceleration) {
  const SeparationConfig c;
  JointVector qd = JointVector::Zero();
  qd(1) = 2.0;   // 2 / 10 = 0.2 s
  qd(5) = -4.5;  // 4.5 / 30 = 0.15 s
  EXPECT_DOUBLE_EQ(stopping_time_s(c.stop_decel_radps2, qd), 0.2);
  EXPECT_DOUBLE_EQ(stopping_time_s(c.stop_decel_radps2, JointVector::Zero()), 0.0);
  JointVector soft = c.stop_decel_radps2;
  soft(1) = 5.0;  // a drive configured to brake softer stops later
  EXPECT_DOUBLE_EQ(stopping_time_s(soft, qd), 0.4);
}

TEST(ProtectiveSeparation, HumanTermIsHisSpeedOverReactionAndStopping) {
  const SeparationConfig c;
  const double t_r = reaction_time_s(c);
  EXPECT_DOUBLE_EQ(protective_separation(c, 1.6, 0.0, 0.2, 0.0).s_h_m, 1.6 * (t_r + 0.2));
  EXPECT_DOUBLE_EQ(protective_separation(c, 0.4, 0.0, 0.0, 0.0).s_h_m, 0.4 * t_r);
  EXPECT_DOUBLE_EQ(protective_separation(c, -0.3, 0.0, 0.2, 0.0).s_h_m, 0.0);  // receding
}

TEST(ProtectiveSeparation, RobotTermsAreItsReactionAndBrakingTravel) {
  const SeparationConfig c;
  const double t_r = reaction_time_s(c);
  const ProtectiveSeparation p = protective_separation(c, 0.0, 1.0, 0.2, 0.0);
  EXPECT_DOUBLE_EQ(p.s_r_m, 1.0 * t_r);
  EXPECT_DOUBLE_EQ(p.s_s_m, 0.5 * 1.0 * 0.2);  // constant deceleration from 1 m/s over 0.2 s
  const ProtectiveSeparation away = protective_separation(c, 0.0, -1.0, 0.2, 0.0);
  EXPECT_DOUBLE_EQ(away.s_r_m, 0.0);
  EXPECT_DOUBLE_EQ(away.s_s_m, 0.0);
}

TEST(ProtectiveSeparation, UncertaintyAndIntrusionTermsAndTheSum) {
  SeparationConfig c;
  EXPECT_DOUBLE_EQ(position_uncertainty_m(c, 0.01), 0.03);  // 3 sigma beats the 2 cm floor
  EXPECT_DOUBLE_EQ(position_uncertainty_m(c, 0.001), c.z_d_min_m);
  c.z_d_sigma = 2.0;
  EXPECT_DOUBLE_EQ(position_uncertainty_m(c, 0.05), 0.1);
  const ProtectiveSeparation p = protective_separation(c, 0.4, 1.0, 0.2, 0.03);
  EXPECT_DOUBLE_EQ(p.c_m, c.intrusion_c_m);
  EXPECT_DOUBLE_EQ(p.z_d_m, 0.03);
  EXPECT_DOUBLE_EQ(p.z_r_m, c.z_r_m);
  EXPECT_DOUBLE_EQ(p.total_m, p.s_h_m + p.s_r_m + p.s_s_m + p.c_m + p.z_d_m + p.z_r_m);
}

// --- v_h: the tracked estimate only while the track is trusted ----------------------------------

// A track that counts: confirmed, measured a latency ago, consistent.
HumanEstimate trusted_track() {
  HumanEstimate h;
  h.tracked = true;
  h.consecutive_updates = 10;
  h.measurement_time_ns = from_seconds(1.0);
  h.time_ns = from_seconds(1.15);
  h.last_nis_per_dof = 1.0;
  h.last_gated_joints = 0;
  for (auto& c : h.velocity_cov_base_m2ps2) c.setZero();
  for (auto& v : h.velocity_base_mps) v.setZero();
  for (auto& p : h.joint_base_m) p = Vector3d(2.0, 0.0, 1.0);
  return h;
}

TEST(HumanSpeed, TheIsoSpeedUnlessTheTrackIsConfirmedCurrentAndConsistent) {
  const SeparationConfig c;
  EXPECT_EQ(track_trust(c, nullptr), HumanSpeedSource::kUntracked);
  HumanEstimate h = trusted_track();
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kTracked);
  h.tracked = false;
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kUntracked);
  h = trusted_track();
  h.consecutive_updates = c.confirm_frames - 1;  // a track's first frames, or after a dropout
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kFirstFrames);
  h.consecutive_updates = c.confirm_frames;
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kTracked);
  // No new measurement for longer than the latency, perception and a frame gap allow.
  h.time_ns = h.measurement_time_ns +
              from_seconds(c.sensor_latency_s + c.perception_s + c.dropout_gap_s + 0.001);
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kDropout);
  h = trusted_track();
  h.last_gated_joints = 1;  // the last update disagreed with the prediction somewhere
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kInconsistent);
  h = trusted_track();
  h.last_nis_per_dof = c.max_nis_per_dof * 1.01;
  EXPECT_EQ(track_trust(c, &h), HumanSpeedSource::kInconsistent);
}

// The sigma's share stops at the standard's speed (ISO 13855's K, the config's human_speed_mps):
// an uncertain track is no worse than no track. A speed the track measures above it counts.
TEST(HumanSpeed, TheSigmasShareStopsAtTheStandardsSpeed) {
  ArmCapsules caps;
  const int n = arm_capsules(model(), JointVector::Zero(), caps);
  HumanEstimate h = trusted_track();
  h.velocity_base_mps[3] = Vector3d(-0.5, 0, 0);                            // 0.5 m/s at the arm
  h.velocity_cov_base_m2ps2[3] = Eigen::Vector3d(0.25, 0, 0).asDiagonal();  // 0.5 m/s sd
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0), 2.0, 0.03);       // uncapped: 0.5 + 1.5
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0, 1.6), 1.6, 1e-9);
  SeparationConfig c;
  EXPECT_NEAR(human_speed(c, &h, caps, n).v_h_mps, c.human_speed_mps, 1e-9);
  h.velocity_base_mps[3] = Vector3d(-2.2, 0, 0);  // measured faster than K: the measurement
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0, 1.6), 2.2, 0.05);
}

TEST(HumanSpeed, TrackedSpeedIsTheComponentTowardsTheArmPlusKSigma) {
  ArmCapsules caps;
  const int n = arm_capsules(model(), JointVector::Zero(), caps);
  HumanEstimate h = trusted_track();  // every joint at (2, 0, 1): in front of the arm (+x)
  h.velocity_base_mps[3] = Vector3d(-0.5, 0, 0);  // straight at the arm
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0), 0.5, 0.02);
  h.velocity_base_mps[3] = Vector3d(0, 0.8, 0);  // sideways: nothing towards it
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0), 0.0, 0.05);
  h.velocity_base_mps[3] = Vector3d(0.5, 0, 0);  // walking off
  EXPECT_DOUBLE_EQ(tracked_speed_towards_mps(caps, n, h, 3.0), 0.0);
  // Its uncertainty: 0.1 m/s sd along x, k = 3, on a standing person.
  h.velocity_base_mps[3].setZero();
  h.velocity_cov_base_m2ps2[3] = Eigen::Vector3d(0.01, 0, 0).asDiagonal();
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 3.0), 0.3, 0.01);
  EXPECT_NEAR(tracked_speed_towards_mps(caps, n, h, 1.0), 0.1, 0.01);
  // Trusted: that figure; not trusted: ISO 13855.
  SeparationConfig c;
  EXPECT_NEAR(human_speed(c, &h, caps, n).v_h_mps, 0.3, 0.01);
  h.consecutive_updates = 0;
  const HumanSpeed iso = human_speed(c, &h, caps, n);
  EXPECT_EQ(iso.source, HumanSpeedSource::kFirstFrames);
  EXPECT_DOUBLE_EQ(iso.v_h_mps, 1.6);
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

// People nobody tracks at these points (the guard's input), each with Z_d = the depth noise.
UntrackedPoints untracked_at(std::initializer_list<Vector3d> points) {
  UntrackedPoints u;
  for (const Vector3d& p : points) u.add({p, 0.02}, 0.0);
  return u;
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
  h.v_h_mps = 0.5;
  const double d0 = arm_separation(model(), q, h);
  ASSERT_NEAR(d0, 0.25, 1e-9);
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const GuardResult towards = guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2);
  EXPECT_TRUE(towards.limited);
  EXPECT_LT(towards.scale, 1.0);
  // What goes out keeps the grown margin, or does not reduce the separation.
  EXPECT_TRUE(towards.margin_next_m >= 0.2 ||
              arm_separation(model(), towards.q_next_rad, h) >= d0 - 1e-12);
  const GuardResult away = guard_step(model(), sep(), q, q - qd * dt, -qd, h, 0.2);
  EXPECT_FALSE(away.limited);
  EXPECT_DOUBLE_EQ(away.scale, 1.0);
  // Far away: unchanged.
  const BodyCylinders far = trunk_in_front(2.0);
  h.cylinders = &far;
  EXPECT_FALSE(guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2).limited);
}

// Nobody knows how fast an untracked person moves: the same point that a static tracked person's
// depth point lets the arm approach holds it back when it is someone untracked (1.6 m/s).
TEST(SeparationGuard, AnUntrackedPersonsPointGrowsAtTheWorstCaseSpeed) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const Vector3d point = flange_pose(model(), q).translation() + Vector3d(0.07 + 0.6, 0, 0);
  HumanObstacle tracked;
  tracked.present = tracked.has_depth_point = true;
  tracked.depth_point_base_m = point;
  const double d0 = arm_separation(model(), q, tracked);
  ASSERT_GT(d0, 0.5);
  ASSERT_LT(d0, 0.7);
  EXPECT_FALSE(guard_step(model(), sep(), q, q + qd * dt, qd, tracked, 0.2).limited);
  HumanObstacle untracked;
  untracked.present = true;
  untracked.untracked = untracked_at({point});
  untracked.untracked_v_h_mps = 1.6;
  EXPECT_DOUBLE_EQ(arm_separation(model(), q, untracked), d0);
  const GuardResult g = guard_step(model(), sep(), q, q + qd * dt, qd, untracked, 0.2);
  EXPECT_TRUE(g.limited);
  EXPECT_LT(g.scale, 1.0);
  // Moving away from him is still allowed.
  EXPECT_FALSE(guard_step(model(), sep(), q, q - qd * dt, -qd, untracked, 0.2).limited);
}

// Two people nobody tracks, one on each side of the flange: a step away from the nearer one is
// a retreat from him alone, but it closes on the one behind, who is within his S_p as well. The
// far-side one governs: the step is not let through. With the single nearest point of before,
// the guard never saw him and passed it.
TEST(SeparationGuard, ARetreatFromOneUntrackedPersonMustNotCloseOnAnother) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const Vector3d f = flange_pose(model(), q).translation();
  const JointVector back = -qd;  // swings the flange away from `front`, towards `behind`
  Jacobian6 j;
  flange_jacobian(model(), q, j);
  const Vector3d along = (j.topRows<3>() * back).normalized();
  const Vector3d front = f + Vector3d(0.07 + 0.40, 0, 0);
  HumanObstacle one;
  one.present = true;
  one.untracked_v_h_mps = 1.6;
  one.untracked = untracked_at({front});
  // Where the back swing takes the flange: a point it approaches, farther from the arm than
  // `front` and within his S_p (about 0.75 m at this speed).
  Vector3d behind = Vector3d::Zero();
  bool found = false;
  const std::array<Vector3d, 5> dirs = {
      along, (along + Vector3d::UnitZ()).normalized(), (along - Vector3d::UnitZ()).normalized(),
      (along + Vector3d::UnitY()).normalized(), (along - Vector3d::UnitY()).normalized()};
  for (double k = 0.45; k < 0.9 && !found; k += 0.05) {
    for (const Vector3d& dir : dirs) {
      HumanObstacle h = one;
      h.untracked = untracked_at({f + k * dir});
      const double d0 = arm_separation(model(), q, h);
      const double d1 = arm_separation(model(), q + back * dt, h);
      if (d0 > arm_separation(model(), q, one) + 0.02 && d0 < 0.7 && d1 < d0) {
        behind = f + k * dir;
        found = true;
        break;
      }
    }
  }
  ASSERT_TRUE(found);
  const GuardResult alone = guard_step(model(), sep(), q, q + back * dt, back, one, 0.2);
  ASSERT_LT(alone.margin_next_m, 0.2);  // inside his S_p: only a retreat passes
  EXPECT_FALSE(alone.limited);          // and it is one
  HumanObstacle both = one;
  both.untracked = untracked_at({front, behind});
  // He is not the nearest: the one in front governs the separation, the one behind the step.
  ASSERT_DOUBLE_EQ(arm_separation(model(), q, both), arm_separation(model(), q, one));
  const GuardResult g = guard_step(model(), sep(), q, q + back * dt, back, both, 0.2);
  EXPECT_TRUE(g.limited);
  EXPECT_TRUE(g.protective_stop);  // every scale closes on him
  // In the order given or the other: the slots are a set.
  both.untracked = untracked_at({behind, front});
  EXPECT_TRUE(guard_step(model(), sep(), q, q + back * dt, back, both, 0.2).protective_stop);
}

// An untracked reading is a reaction time old and has no velocity: within v_h T_r + Z_d of it
// the person may be on any side of it, so a step away from the reading is no retreat there (it
// may close on him where he is now). Just beyond that reach the same step still is one.
TEST(SeparationGuard, NoRetreatWithinAnUntrackedPersonsReach) {
  const JointVector q = JointVector::Zero();
  const JointVector back = -forward_swing();  // swings the flange away from +x
  const double dt = 0.004;
  const Vector3d f = flange_pose(model(), q).translation();
  const double reach = 1.6 * reaction_time_s(sep()) + 0.02;
  HumanObstacle h;
  h.present = true;
  h.untracked_v_h_mps = 1.6;
  const auto step_at = [&](double surface_distance_m) {
    h.untracked = untracked_at({f + Vector3d(0.07 + surface_distance_m, 0, 0)});
    return guard_step(model(), sep(), q, q + back * dt, back, h, 0.2);
  };
  const GuardResult outside = step_at(reach + 0.03);
  ASSERT_LT(outside.margin_next_m, 0.2);  // inside his S_p: only a retreat passes
  EXPECT_FALSE(outside.limited);
  const GuardResult inside = step_at(reach - 0.03);
  EXPECT_TRUE(inside.limited);
  EXPECT_TRUE(inside.protective_stop);
}

// Each untracked person's own Z_d counts: the same point passes with the depth noise and is held
// back when it may be farther off.
TEST(SeparationGuard, EachUntrackedPersonKeepsHisOwnPositionUncertainty) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const Vector3d f = flange_pose(model(), q).translation();
  HumanObstacle h;
  h.present = true;
  h.untracked_v_h_mps = 1.6;
  h.untracked = untracked_at({f + Vector3d(0.07 + 1.2, 0, 0)});
  const GuardResult plain = guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2);
  ASSERT_FALSE(plain.limited);
  h.untracked[0].z_d_m = plain.margin_next_m;  // more uncertain than the margin left
  EXPECT_TRUE(guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2).limited);
}

// The tracked cylinders may be off the true body by Z_d: the guard keeps that much more.
TEST(SeparationGuard, KeepsTheTrackedPersonsPositionUncertaintyToo) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const BodyCylinders body = trunk_in_front(0.6);
  HumanObstacle h;
  h.present = true;
  h.cylinders = &body;
  EXPECT_FALSE(guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2).limited);
  h.z_d_m = 0.2;
  EXPECT_TRUE(guard_step(model(), sep(), q, q + qd * dt, qd, h, 0.2).limited);
}

// The guard's margin is the separation minus S_p of the same terms: C and Z_r count, and T_s
// follows the drives' quick-stop deceleration.
TEST(SeparationGuard, ItsMarginIsTheSeparationMinusSpOfTheSameTerms) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const BodyCylinders body = trunk_in_front(0.6);
  HumanObstacle h;
  h.present = true;
  h.cylinders = &body;
  h.v_h_mps = 0.3;
  h.z_d_m = 0.03;
  const double d0 = arm_separation(model(), q, h);
  SeparationConfig c;
  const GuardResult g = guard_step(model(), c, q, q, qd, h, 0.2);
  // v_r: the fastest capsule end point, which for this swing is the flange capsule's lower end.
  const double t_s = stopping_time_s(c.stop_decel_radps2, qd);
  const double s_p_no_arm = protective_separation(c, 0.3, 0.0, t_s, 0.03).total_m;
  EXPECT_LT(g.margin_now_m, d0 - s_p_no_arm);  // the arm's own travel is in it
  EXPECT_GT(g.margin_now_m, d0 - s_p_no_arm - 1.5 * (reaction_time_s(c) + 0.5 * t_s));
  SeparationConfig more = c;
  more.intrusion_c_m += 0.1;
  EXPECT_NEAR(guard_step(model(), more, q, q, qd, h, 0.2).margin_now_m, g.margin_now_m - 0.1, 1e-9);
  more = c;
  more.z_r_m += 0.05;
  EXPECT_NEAR(guard_step(model(), more, q, q, qd, h, 0.2).margin_now_m, g.margin_now_m - 0.05,
              1e-9);
  more = c;
  more.stop_decel_radps2 *= 0.5;  // drives that brake softer: a longer T_s, less margin
  EXPECT_LT(guard_step(model(), more, q, q, qd, h, 0.2).margin_now_m, g.margin_now_m - 0.01);
}

// Speed scaling first; when no scale passes, a protective stop (braking at the drives' limits),
// whatever the planner asked.
TEST(SeparationGuard, ScalesFirstThenStopsProtectively) {
  const JointVector q = JointVector::Zero();
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  const BodyCylinders body = trunk_in_front(0.9);
  HumanObstacle h;
  h.present = true;
  h.cylinders = &body;
  h.v_h_mps = 0.2;
  // A slower swing still passes, the full one does not.
  const JointVector fast = 3.0 * qd;
  const GuardResult scaled = guard_step(model(), sep(), q, q + fast * dt, fast, h, 0.2);
  EXPECT_TRUE(scaled.limited);
  EXPECT_GT(scaled.scale, 0.0);
  EXPECT_FALSE(scaled.protective_stop);
  EXPECT_GE(scaled.margin_next_m, 0.2);
  // An untracked person right there at the ISO speed: nothing passes, the arm brakes.
  h.untracked = untracked_at({flange_pose(model(), q).translation() + Vector3d(0.07 + 0.45, 0, 0)});
  h.untracked_v_h_mps = 1.6;
  const GuardResult stop = guard_reachable_step(model(), sep(), q, qd, qd, dt, h, 0.2);
  EXPECT_TRUE(stop.protective_stop);
  EXPECT_DOUBLE_EQ(stop.scale, 0.0);
  const JointVector qd_out = (stop.q_next_rad - q) / dt;
  EXPECT_TRUE(braking_at_limits(model().limits(), qd, qd_out, dt));
}

// More untracked people than slots: the situation's governing separation is still the nearest
// of them all, and the guard's slots hold him (the last slot keeps the nearest of the rest).
TEST(Situation, MoreUntrackedPeopleThanSlotsAreAllCovered) {
  const JointVector q = JointVector::Zero();
  const Vector3d f = flange_pose(model(), q).translation();
  // Six people at 1.2, 1.0, 0.8, 0.6, 0.4 and 0.3 m beyond the flange capsule's surface, in
  // order of arrival: the nearest come last, when the slots are full.
  const std::array<double, 6> gaps = {1.2, 1.0, 0.8, 0.6, 0.4, 0.3};
  UntrackedPoints all;
  ArmCapsules caps;
  const int n = arm_capsules(model(), q, caps);
  for (double gap : gaps) {
    const Vector3d p = f + Vector3d(0.07 + gap, 0, 0);
    all.add({p, 0.0}, depth_point_distance(caps, n, p).distance_m);
  }
  ASSERT_EQ(all.size(), kMaxUntrackedPeople);
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.untracked = all;
  const Situation s = assess(SafetyConfig{}, in);
  const double nearest = depth_point_distance(caps, n, f + Vector3d(0.07 + 0.3, 0, 0)).distance_m;
  EXPECT_NEAR(s.separation_m, nearest, 1e-9);
  EXPECT_NEAR(s.untracked.distance_m, nearest, 1e-9);
  ASSERT_EQ(s.obstacle.untracked.size(), kMaxUntrackedPeople);
  // The guard sees the nearest: a step towards them all is held back as with him alone.
  HumanObstacle him;
  him.present = true;
  him.untracked_v_h_mps = s.obstacle.untracked_v_h_mps;
  him.untracked = untracked_at({f + Vector3d(0.07 + 0.3, 0, 0)});
  const JointVector qd = forward_swing();
  const GuardResult g_all = guard_step(model(), sep(), q, q + qd * 0.004, qd, s.obstacle, 0.2);
  const GuardResult g_him = guard_step(model(), sep(), q, q + qd * 0.004, qd, him, 0.2);
  EXPECT_DOUBLE_EQ(g_all.margin_now_m, g_him.margin_now_m);
  EXPECT_DOUBLE_EQ(g_all.scale, g_him.scale);
}

// An untracked person alone makes the scene occupied; his point governs when nearest, and the
// guard gets him at the configured worst-case speed; the tracking error reaches the guard.
TEST(Situation, AnUntrackedPersonCountsAtTheWorstCaseSpeed) {
  const JointVector q = JointVector::Zero();
  const Vector3d f = flange_pose(model(), q).translation();
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.untracked.add({f + Vector3d(0, 0, -0.05 - 0.06 - 0.15), 0.0}, 0.15);  // below the flange
  SafetyConfig config;
  config.separation.human_speed_mps = 1.7;
  Situation s = assess(config, in);
  EXPECT_TRUE(s.present);
  EXPECT_TRUE(s.untracked.valid);
  EXPECT_NEAR(s.separation_m, 0.15, 1e-6);
  ASSERT_EQ(s.obstacle.untracked.size(), 1);
  EXPECT_DOUBLE_EQ(s.obstacle.untracked[0].z_d_m, config.separation.z_d_min_m);
  EXPECT_DOUBLE_EQ(s.obstacle.untracked_v_h_mps, 1.7);
  EXPECT_DOUBLE_EQ(s.speed.v_h_mps, 1.7);  // nobody tracked: the ISO speed governs S_p too
  EXPECT_DOUBLE_EQ(s.protective.v_h_mps, 1.7);
  EXPECT_EQ(s.obstacle.cylinders, nullptr);
  // With a tracked person farther away, the untracked point still governs.
  HumanEstimate h;
  h.tracked = true;
  h.cylinders = trunk_in_front(0.4);
  for (auto& c : h.joint_cov_base_m2) c = 0.05 * 0.05 * Eigen::Matrix3d::Identity();
  in.human = &h;
  s = assess(config, in);
  EXPECT_NEAR(s.separation_m, 0.15, 1e-6);
  // Z_d of the governing bone, the same for the guard and S_p.
  EXPECT_NEAR(s.obstacle.z_d_m, config.separation.z_d_sigma * 0.05, 1e-9);
  // A track in its first frames: the ISO speed for him as well.
  EXPECT_EQ(s.speed.source, HumanSpeedSource::kFirstFrames);
  EXPECT_DOUBLE_EQ(s.obstacle.v_h_mps, 1.7);
  // A well-tracked person: still the depth noise.
  for (auto& c : h.joint_cov_base_m2) c = 1e-6 * Eigen::Matrix3d::Identity();
  EXPECT_DOUBLE_EQ(assess(config, in).obstacle.z_d_m, config.separation.z_d_min_m);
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
// --- Two tracked people (issue 16 part 2) ------------------------------------------------------

// A trusted track of a person whose trunk stands `gap` metres in front of the wrist at q = 0.
HumanEstimate trunk_track(double gap) {
  HumanEstimate h = trusted_track();
  h.cylinders = trunk_in_front(gap);
  for (auto& c : h.joint_cov_base_m2) c = 1e-4 * Eigen::Matrix3d::Identity();
  return h;
}

// Only the second tracked person is near: the situation is his (his separation, his S_p with the
// second track's longer reaction), and the guard slows a step towards him and stops one that no
// scale makes safe, while the first person alone (far) lets both pass.
TEST(Situation, TheSecondTrackedPersonGovernsWhenOnlyHeIsNear) {
  const JointVector q = JointVector::Zero();
  const HumanEstimate far = trunk_track(2.0);
  const HumanEstimate near = trunk_track(0.3);
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.human = &far;
  const SafetyConfig config;
  const Situation alone = assess(config, in);
  EXPECT_NEAR(alone.separation_m, 2.0, 1e-9);
  EXPECT_EQ(alone.governing, 0);
  in.second = &near;
  const Situation s = assess(config, in);
  EXPECT_EQ(s.governing, 1);
  EXPECT_EQ(s.human, &near);
  EXPECT_EQ(s.other_human, &far);
  EXPECT_NEAR(s.separation_m, 0.3, 1e-9);
  EXPECT_NEAR(s.other_separation_m, 2.0, 1e-9);
  EXPECT_EQ(s.obstacle.cylinders, &near.cylinders);
  EXPECT_EQ(s.obstacle.second.cylinders, &far.cylinders);
  EXPECT_TRUE(s.obstacle.lagged);
  // His T_r counts the cycles his filter step waits behind the first's.
  const SeparationConfig lagged = second_track_config(config.separation);
  EXPECT_EQ(lagged.reaction_cycles, config.separation.reaction_cycles + kSecondTrackLagCycles);
  EXPECT_NEAR(s.protective.t_react_s, reaction_time_s(lagged), 1e-12);
  EXPECT_GT(reaction_time_s(lagged), reaction_time_s(config.separation));
  // The same person as the first track: the same separation, the shorter reaction.
  SceneInput swapped = in;
  swapped.human = &near;
  swapped.second = &far;
  const Situation first = assess(config, swapped);
  EXPECT_EQ(first.governing, 0);
  EXPECT_NEAR(first.separation_m, 0.3, 1e-9);
  EXPECT_LT(first.protective.t_react_s, s.protective.t_react_s);

  // The guard on a forward swing of the flange (towards the near trunk).
  const JointVector qd = forward_swing();
  const double dt = 0.004;
  EXPECT_FALSE(
      guard_step(model(), config.separation, q, q + qd * dt, qd, alone.obstacle, 0.2).limited);
  const GuardResult slowed =
      guard_step(model(), config.separation, q, q + qd * dt, qd, s.obstacle, 0.2);
  EXPECT_TRUE(slowed.limited);
  EXPECT_LT(slowed.scale, 1.0);
  // The near person as the other tracked body (not the governing one) holds the step back too.
  HumanObstacle both;
  both.present = true;
  both.cylinders = &far.cylinders;
  both.v_h_mps = 0.5;
  both.second.cylinders = &near.cylinders;
  both.second.v_h_mps = 0.5;
  both.second.lagged = true;
  EXPECT_TRUE(guard_step(model(), config.separation, q, q + qd * dt, qd, both, 0.2).limited);
  both.second = TrackedBody{};
  EXPECT_FALSE(guard_step(model(), config.separation, q, q + qd * dt, qd, both, 0.2).limited);
  // Inside his S_p at once (0.05 m): the reachable guard brakes (protective stop).
  const HumanEstimate touching = trunk_track(0.05);
  in.second = &touching;
  const Situation close = assess(config, in);
  const GuardResult stop =
      guard_reachable_step(model(), config.separation, q, qd, qd, dt, close.obstacle, 0.2);
  EXPECT_TRUE(stop.protective_stop || stop.scale < 0.05);
}

// A second tracked person's depth point (perception's, or the sensor's second skeleton before
// his track is up) counts with his v_h: untracked, the ISO speed.
TEST(Situation, TheSecondPersonsPointCountsBeforeHisTrackIsUp) {
  const JointVector q = JointVector::Zero();
  const Vector3d f = flange_pose(model(), q).translation();
  SceneInput in;
  in.model = &model();
  in.q_rad = q;
  in.has_second_depth_point = true;
  in.second_depth_point_base_m = f + Vector3d(0, 0, -0.05 - 0.06 - 0.2);
  SafetyConfig config;
  config.separation.human_speed_mps = 1.6;
  const Situation s = assess(config, in);
  EXPECT_TRUE(s.present);
  EXPECT_EQ(s.governing, 1);
  EXPECT_NEAR(s.separation_m, 0.2, 1e-6);
  EXPECT_EQ(s.speed.source, HumanSpeedSource::kUntracked);
  EXPECT_DOUBLE_EQ(s.obstacle.v_h_mps, 1.6);
  EXPECT_TRUE(s.obstacle.has_depth_point);
}

}  // namespace aca
