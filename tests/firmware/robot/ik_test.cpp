// IK: convergence on 10000 random reachable poses, limits, singularities, no heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "firmware/robot/ik.hpp"
#include "firmware/robot/pose_error.hpp"
#include "platform/memory/alloc_counter.hpp"

namespace aca {
namespace {

// Uniform within the limits less the IK's margin (targets the IK is allowed to reach).
JointVector random_q(std::mt19937_64& rng, const RobotModel& m) {
  const JointLimits& l = m.limits();
  const double margin = 2.0 * m.config().ik.joint_limit_margin_rad;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j) {
    q(j) = l.q_min_rad(j) + margin + u(rng) * (l.q_max_rad(j) - l.q_min_rad(j) - 2 * margin);
  }
  return q;
}

struct Stats {
  int n = 0, converged = 0, max_iterations = 0;
  double sum_iterations = 0, max_position_m = 0, max_orientation_rad = 0;
  double sum_position_m = 0;
};

// perturbation_rad < 0: start from the fixed home seed instead.
Stats solve_random_poses(int count, double perturbation_rad, unsigned seed) {
  const RobotModel model{RobotConfig{}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> du(-1.0, 1.0);
  Stats s;
  for (int i = 0; i < count; ++i) {
    const JointVector q_true = random_q(rng, model);
    const Eigen::Isometry3d target = flange_pose(model, q_true);
    JointVector q_seed = model.config().home_q_rad;
    if (perturbation_rad >= 0) {
      for (int j = 0; j < kArmJoints; ++j) q_seed(j) = q_true(j) + perturbation_rad * du(rng);
    }
    const IkSolveResult r = solve_ik(model, q_seed, target);
    ++s.n;
    if (!r.converged) continue;
    ++s.converged;
    s.sum_iterations += r.iterations;
    s.max_iterations = std::max(s.max_iterations, r.iterations);
    s.sum_position_m += r.position_error_m;
    s.max_position_m = std::max(s.max_position_m, r.position_error_m);
    s.max_orientation_rad = std::max(s.max_orientation_rad, r.orientation_error_rad);
    // The answer really is a pose solution within the limits (checked independently).
    const Eigen::Isometry3d reached = flange_pose(model, r.q_rad);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-6);
    EXPECT_TRUE((r.q_rad.array() >= model.limits().q_min_rad.array()).all());
    EXPECT_TRUE((r.q_rad.array() <= model.limits().q_max_rad.array()).all());
  }
  return s;
}

void print(const char* name, const Stats& s) {
  std::printf(
      "[ IK %s ] %d/%d converged (%.2f %%), iterations mean %.2f max %d, position error mean "
      "%.2e max %.2e m, orientation error max %.2e rad\n",
      name, s.converged, s.n, 100.0 * s.converged / s.n,
      s.converged ? s.sum_iterations / s.converged : 0.0, s.max_iterations,
      s.converged ? s.sum_position_m / s.converged : 0.0, s.max_position_m, s.max_orientation_rad);
}

TEST(Ik, ConvergesOn10000RandomReachablePosesFromAPerturbedSeed) {
  const Stats s = solve_random_poses(10000, 0.3, 42);
  print("seed = truth +- 0.3 rad", s);
  const RobotConfig c;
  // >= 99.8 %: the rest are local minima where the perturbed seed lies across a joint limit from
  // the true solution (clamped there by the limit avoidance), reported in docs/robot.md.
  EXPECT_GE(s.converged, 9980);
  EXPECT_LE(s.max_position_m, c.ik.solve_tolerance_m);
  EXPECT_LE(s.max_orientation_rad, c.ik.solve_tolerance_rad);
  EXPECT_LT(s.sum_iterations / s.converged, 10.0);
}

// From one fixed seed the solver must also find some solution for most poses (a global IK is
// not promised: the arm has up to 8 branches and joint limits cut some off).
TEST(Ik, ConvergesOnMostRandomPosesFromTheHomeSeed) {
  const Stats s = solve_random_poses(2000, -1.0, 43);
  print("seed = home", s);
  EXPECT_GE(s.converged, 2000 * 2 / 3);
}

TEST(Ik, StepRespectsVelocityAndPositionLimits) {
  const RobotModel model{RobotConfig{}};
  const JointLimits& l = model.limits();
  std::mt19937_64 rng(5);
  const double dt = 0.004;
  for (int trial = 0; trial < 500; ++trial) {
    // Start anywhere within the limits, aim far away (big errors -> big rates).
    JointVector q = random_q(rng, model);
    const Eigen::Isometry3d far = flange_pose(model, random_q(rng, model));
    PoseTarget t;
    t.p_base_m = far.translation();
    t.r_base = Eigen::Quaterniond(far.linear());
    t.v_base_mps = Eigen::Vector3d(3, -3, 3);
    for (int k = 0; k < 50; ++k) {
      const IkStepResult r = ik_step(model, q, t, dt);
      ASSERT_TRUE(r.qd_radps.allFinite());
      ASSERT_TRUE((r.qd_radps.cwiseAbs().array() <= l.qd_max_radps.array() * (1 + 1e-12)).all());
      ASSERT_TRUE((r.q_next_rad.array() >= l.q_min_rad.array()).all()) << r.q_next_rad.transpose();
      ASSERT_TRUE((r.q_next_rad.array() <= l.q_max_rad.array()).all()) << r.q_next_rad.transpose();
      q = r.q_next_rad;
    }
  }
}

// A joint pinned at its limit is dropped from the task and the others keep the position task.
TEST(Ik, KeepsThePositionTaskWhileAJointSitsAtItsLimit) {
  const JointVector q0 = joint_vector(0.2, 0.4, -0.1, 0.0, 0.6, 0.1);
  RobotConfig config;
  // Joint 1 (the base) may move only +-0.03 rad: a sideways move needs the wrist instead.
  config.limits.q_min_rad(0) = q0(0) - 0.03;
  config.limits.q_max_rad(0) = q0(0) + 0.03;
  const RobotModel model{config};
  const Eigen::Isometry3d start = flange_pose(model, q0);
  // Move the flange sideways at 0.2 m/s for 0.3 s (6 cm; the base alone would turn 0.08 rad).
  JointVector q = q0;
  PoseTarget t;
  t.r_base = Eigen::Quaterniond(start.linear());
  t.v_base_mps = Eigen::Vector3d(0, 0.2, 0);
  double max_err = 0;
  unsigned clamped = 0;
  const double dt = 0.004;
  for (int k = 0; k < 75; ++k) {
    t.p_base_m = start.translation() + t.v_base_mps * (k * dt);
    const IkStepResult r = ik_step(model, q, t, dt);
    max_err = std::max(max_err, r.position_error_m);
    clamped |= r.clamped_joints;
    q = r.q_next_rad;
  }
  EXPECT_NE(clamped & 1u, 0u) << "the test must drive joint 1 into its limit";
  EXPECT_LE(q(0), config.limits.q_max_rad(0));
  EXPECT_LT(max_err, 1e-3);
}

// At the wrist singularity (q5 = 90 deg, axes 4 and 6 aligned) the damped step stays bounded.
TEST(Ik, DampedAtTheWristSingularity) {
  const RobotModel model{RobotConfig{}};
  const JointVector q = joint_vector(0.0, 0.3, 0.0, 0.0, M_PI / 2, 0.0);
  const Eigen::Isometry3d pose = flange_pose(model, q);
  PoseTarget t;
  t.p_base_m = pose.translation();
  // Ask for a rotation about an axis the singular wrist cannot produce instantly.
  t.r_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()) * pose.linear());
  t.w_base_radps = Eigen::Vector3d(0, 0.5, 0);
  const IkStepResult r = ik_step(model, q, t, 0.004);
  EXPECT_TRUE(r.qd_radps.allFinite());
  EXPECT_LT(r.qd_radps.norm(), 20.0);
  // Undamped, the same step is much bigger: check the damping is what bounds it.
  RobotConfig undamped;
  undamped.ik.damping_max = 1e-4;
  const IkStepResult u = ik_step(RobotModel{undamped}, q, t, 0.004);
  EXPECT_GT(u.qd_radps.norm() / std::max(u.velocity_scale, 1e-9),
            r.qd_radps.norm() / std::max(r.velocity_scale, 1e-9));
}

TEST(Ik, PositionHasPriorityOverOrientation) {
  // Pin joints 4..6 so only the arm joints are free: the position task is still met exactly
  // while the orientation (which would need the wrist) is not.
  RobotConfig config;
  for (int j = 3; j < kArmJoints; ++j) {
    config.limits.q_min_rad(j) = -0.0101;
    config.limits.q_max_rad(j) = 0.0101;
  }
  config.ik.joint_limit_margin_rad = 0.01;
  const RobotModel model{config};
  const JointVector q0 = joint_vector(0.1, 0.3, 0.1, 0.0, 0.0, 0.0);
  const Eigen::Isometry3d start = flange_pose(model, q0);
  Eigen::Isometry3d target = start;
  target.translation() += Eigen::Vector3d(0.05, 0.05, -0.05);
  target.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * start.linear();
  const IkSolveResult r = solve_ik(model, q0, target);
  EXPECT_LT(r.position_error_m, 1e-6);
  EXPECT_GT(r.orientation_error_rad, 0.1);
}

TEST(Ik, NoHeapAllocationInStepOrSolve) {
  const RobotModel model{RobotConfig{}};
  const JointVector q = joint_vector(0.1, 0.2, 0.3, 0.4, 0.5, 0.6);
  const Eigen::Isometry3d target = flange_pose(model, joint_vector(0.2, 0.1, 0.4, 0.3, 0.7, 0.5));
  PoseTarget t;
  t.p_base_m = target.translation();
  t.r_base = Eigen::Quaterniond(target.linear());
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  JointVector qq = q;
  for (int k = 0; k < 100; ++k) qq = ik_step(model, qq, t, 0.004).q_next_rad;
  const IkSolveResult r = solve_ik(model, q, target);
  const std::uint64_t after = memory::counted_allocations();
  memory::disarm_allocation_counter();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(after - before, 0u);
  // The counter is live: an allocation while armed is seen.
  memory::arm_allocation_counter();
  static void* volatile sink = nullptr;
  sink = ::operator new(16);
  const std::uint64_t seen = memory::counted_allocations();
  memory::disarm_allocation_counter();
  ::operator delete(sink);
  EXPECT_GT(seen, after);
}

}  // namespace
}  // namespace aca
