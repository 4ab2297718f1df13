// The working path: geometry, time law within the EE limits, rejoining, and the arm following it
// within reach and limits at the 4 ms control period.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "firmware/robot/path.hpp"
#include "firmware/robot/path_check.hpp"
#include "firmware/robot/pose_error.hpp"
#include "platform/memory/alloc_counter.hpp"

namespace aca {
namespace {

constexpr double kDt = 0.004;

TEST(Path, DefaultLoopGeometry) {
  const PathConfig c;
  const WorkingPath path(c);
  ASSERT_EQ(path.segments(), 4);
  // Rectangle-ish loop: 0.6 m across twice, two lifts of hypot(0.1, 0.15).
  const double lift = std::hypot(0.10, 0.15);
  EXPECT_NEAR(path.length_m(), 0.6 + 0.6 + 2 * lift, 1e-12);
  for (int i = 0; i < 4; ++i) {
    const PathSample s = path.sample(path.waypoint_progress(i));
    EXPECT_LT((s.p_base_m - c.p_base_m[static_cast<std::size_t>(i)]).norm(), 1e-12);
  }
  // The span and height the brief asks for.
  EXPECT_NEAR(c.p_base_m[2].y() - c.p_base_m[0].y(), 0.6, 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(c.p_base_m[static_cast<std::size_t>(i)].z(), 0.4);
    EXPECT_LE(c.p_base_m[static_cast<std::size_t>(i)].z(), 0.6);
  }
  // Cyclic: s wraps.
  EXPECT_LT((path.sample(path.length_m() + 0.1).p_base_m - path.sample(0.1).p_base_m).norm(),
            1e-12);
}

TEST(Path, OrientationTurnsAboutAFixedAxisPerSegment) {
  PathConfig c;
  c.r_base[1] = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  const WorkingPath path(c);
  const double s1 = path.waypoint_progress(1);
  EXPECT_LT(orientation_error(c.r_base[1], path.sample(s1).r_base).norm(), 1e-12);
  // Halfway along segment 0 the flange has turned half of 0.8 rad about z.
  const PathSample mid = path.sample(0.5 * s1);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.r_base).angle(), 0.4, 1e-12);
  EXPECT_NEAR(mid.w_per_m_base.z(), 0.8 / s1, 1e-12);
}

TEST(Path, ClosestProgressFindsThePathPoint) {
  const WorkingPath path{PathConfig{}};
  for (double s = 0.0; s < path.length_m(); s += 0.037) {
    const PathSample p = path.sample(s);
    EXPECT_NEAR(path.closest_progress(p.p_base_m), s, 1e-9);
  }
  // A point off the path rejoins at its foot on the nearest segment (segment 2 runs along +y at
  // x = 0.7, z = 0.6).
  const double s = path.closest_progress(Eigen::Vector3d(0.9, 0.1, 0.65));
  EXPECT_LT((path.sample(s).p_base_m - Eigen::Vector3d(0.7, 0.1, 0.6)).norm(), 1e-9);
}

// Runs the time law for one cycle and checks the EE speed and acceleration limits.
TEST(Path, TimeLawStaysWithinTheEeLimitsAndCloses) {
  const PathConfig c;
  const WorkingPath path(c);
  PathState st;
  double t = 0.0, covered = 0.0, v_max = 0.0, a_max = 0.0, prev_v = 0.0;
  int stops = 0;
  while (covered < path.length_m() - 1e-9 && t < 60.0) {
    const double s0 = st.s_m;
    path.advance(st, kDt);
    t += kDt;
    covered += st.s_m >= s0 ? st.s_m - s0 : st.s_m + path.length_m() - s0;
    v_max = std::max(v_max, st.s_dot_mps);
    if (st.s_dot_mps > 0 || prev_v > 0)
      a_max = std::max(a_max, std::abs(st.s_dot_mps - prev_v) / kDt);
    if (st.dwell_left_s > 0 && prev_v > 0) ++stops;
    prev_v = st.s_dot_mps;
  }
  EXPECT_EQ(stops, 4);
  EXPECT_LE(v_max, c.speed_mps + 1e-12);
  EXPECT_GT(v_max, 0.9 * c.speed_mps);  // the 0.6 m segments reach cruise speed
  // The discrete braking curve may brake a little harder in its last steps.
  EXPECT_LE(a_max, c.accel_mps2 * 1.10);
  // The integrated cycle matches the analytic trapezoids (less the final dwell still running).
  EXPECT_NEAR(t, path.cycle_time_s() - c.dwell_s, 0.05);
}

TEST(Path, RejoinsFromStandstillMidSegment) {
  const WorkingPath path{PathConfig{}};
  PathState st;
  st.s_m = path.closest_progress(Eigen::Vector3d(0.7, 0.0, 0.6));
  st.s_dot_mps = 0.0;
  for (int k = 0; k < 100; ++k) path.advance(st, kDt);
  EXPECT_GT(st.s_dot_mps, 0.3);
  // speed_scale slows it.
  PathState slow = st;
  for (int k = 0; k < 50; ++k) path.advance(slow, kDt, 0.2);
  EXPECT_LE(slow.s_dot_mps, 0.2 * 0.5 + 1e-12);
}

// The path is within reach and within limits: the arm follows a whole cycle at the control
// period with the flange within 1 mm of the path and every joint within its limits.
TEST(Path, ArmFollowsTheDefaultPathWithin1mmAndWithinLimits) {
  const RobotConfig config;
  const RobotModel model(config);
  WorkingPath path(config.path);
  const PathCheck c = fit_path_to_limits(model, path, config.home_q_rad, kDt);
  std::printf(
      "[ path ] length %.3f m, cycle %.2f s, time scale %.3f, %d steps: max error %.3f mm / %.4f "
      "deg, joint velocity ratio %.3f, acceleration ratio %.3f, closest limit %.1f deg\n",
      path.length_m(), path.cycle_time_s(), path.time_scale(), c.steps,
      c.max_position_error_m * 1e3, c.max_orientation_error_rad * 180 / M_PI, c.max_velocity_ratio,
      c.max_acceleration_ratio, c.min_limit_distance_rad * 180 / M_PI);
  ASSERT_TRUE(c.start_reached);
  EXPECT_LT(c.max_position_error_m, 1e-3);
  EXPECT_LT(c.max_orientation_error_rad, 1e-3);
  EXPECT_LE(c.max_velocity_ratio, 1.0);
  EXPECT_LE(c.max_acceleration_ratio, 1.0);
  EXPECT_GT(c.min_limit_distance_rad, 0.0);
  EXPECT_EQ(c.clamped_joints, 0u);
  EXPECT_GT(c.steps, static_cast<int>(0.9 * path.cycle_time_s() / kDt) - 100);
}

// A path that asks too much of the joints is slowed until it fits.
TEST(Path, FitSlowsAPathThatExceedsTheJointLimits) {
  RobotConfig config;
  config.limits.qd_max_radps *= 0.3;
  config.limits.qdd_max_radps2 *= 0.3;
  const RobotModel model(config);
  WorkingPath path(config.path);
  const PathCheck before = check_path(model, path, config.home_q_rad, kDt);
  ASSERT_GT(std::max(before.max_velocity_ratio, before.max_acceleration_ratio), 1.0)
      << "the test needs a path that is too fast";
  const PathCheck after = fit_path_to_limits(model, path, config.home_q_rad, kDt);
  EXPECT_LT(path.time_scale(), 1.0);
  EXPECT_LE(after.max_velocity_ratio, 1.0);
  EXPECT_LE(after.max_acceleration_ratio, 1.0);
  EXPECT_LT(after.max_position_error_m, 1e-3);
}

TEST(Path, NoHeapAllocationWhileFollowing) {
  const RobotConfig config;
  const RobotModel model(config);
  const WorkingPath path(config.path);
  JointVector q = solve_ik(model, config.home_q_rad,
                           Eigen::Isometry3d(Eigen::Translation3d(config.path.p_base_m[0])))
                      .q_rad;
  PathState st;
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  for (int k = 0; k < 2000; ++k) {
    q = ik_step(model, q, path.target(st), kDt).q_next_rad;
    path.advance(st, kDt);
  }
  const double s = path.closest_progress(Eigen::Vector3d(0.7, 0.0, 0.5));
  const std::uint64_t after = memory::counted_allocations();
  memory::disarm_allocation_counter();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GE(s, 0.0);
}

}  // namespace
}  // namespace aca
