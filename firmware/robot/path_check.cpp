#include "firmware/robot/path_check.hpp"

#include <algorithm>
#include <cmath>

namespace aca {

PathCheck check_path(const RobotModel& model, const WorkingPath& path, const JointVector& seed,
                     double dt_s) {
  PathCheck c;
  const PathSample start = path.sample(0.0);
  Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();
  start_pose.translation() = start.p_base_m;
  start_pose.linear() = start.r_base.toRotationMatrix();
  const IkSolveResult solved = solve_ik(model, seed, start_pose);
  c.start_reached = solved.converged;
  c.q_start = solved.q_rad;
  const JointLimits& l = model.limits();
  c.min_limit_distance_rad = 1e9;

  JointVector q = solved.q_rad;
  JointVector qd_prev = JointVector::Zero();
  PathState state;
  // One cycle: until progress wraps back to the start after covering the path.
  const int max_steps = static_cast<int>(2.0 * path.cycle_time_s() / dt_s) + 10;
  double covered = 0.0;
  for (c.steps = 0; c.steps < max_steps && covered < path.length_m(); ++c.steps) {
    const IkStepResult r = ik_step(model, q, path.target(state), dt_s);
    c.max_position_error_m = std::max(c.max_position_error_m, r.position_error_m);
    c.max_orientation_error_rad = std::max(c.max_orientation_error_rad, r.orientation_error_rad);
    c.max_velocity_ratio = std::max(
        c.max_velocity_ratio, (r.qd_radps.cwiseAbs().cwiseQuotient(l.qd_max_radps)).maxCoeff());
    const JointVector qdd = (r.qd_radps - qd_prev) / dt_s;
    c.max_acceleration_ratio = std::max(
        c.max_acceleration_ratio, (qdd.cwiseAbs().cwiseQuotient(l.qdd_max_radps2)).maxCoeff());
    c.min_velocity_scale = std::min(c.min_velocity_scale, r.velocity_scale);
    c.clamped_joints |= r.clamped_joints;
    c.min_limit_distance_rad = std::min(
        {c.min_limit_distance_rad, (q - l.q_min_rad).minCoeff(), (l.q_max_rad - q).minCoeff()});
    q = r.q_next_rad;
    qd_prev = r.qd_radps;
    const double s_before = state.s_m;
    path.advance(state, dt_s);
    covered +=
        state.s_m >= s_before ? state.s_m - s_before : state.s_m + path.length_m() - s_before;
  }
  return c;
}

PathCheck fit_path_to_limits(const RobotModel& model, WorkingPath& path, const JointVector& seed,
                             double dt_s, int attempts) {
  PathCheck c = check_path(model, path, seed, dt_s);
  for (int i = 0; i < attempts && (c.max_velocity_ratio > 1.0 || c.max_acceleration_ratio > 1.0);
       ++i) {
    // Speeds scale with k, accelerations with k^2; 5 % headroom for the feedback's share.
    const double k = 0.95 * std::min(1.0 / std::max(c.max_velocity_ratio, 1.0),
                                     1.0 / std::sqrt(std::max(c.max_acceleration_ratio, 1.0)));
    path.scale_time(k);
    c = check_path(model, path, seed, dt_s);
  }
  return c;
}

}  // namespace aca
