#include "firmware/planning/plan_common.hpp"

#include "firmware/robot/joint_motion_limits.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/robot/capsules.hpp"
#include "firmware/robot/pose_error.hpp"
#include "firmware/safety/separation_guard.hpp"

namespace aca::planning {

Eigen::Matrix<double, 3, kArmJoints> point_jacobian3(const LinkFrames& frames, int link,
                                                     const Eigen::Vector3d& p_base) {
  Jacobian6 j;
  point_jacobian(frames, link, p_base, j);
  return j.topRows<3>();
}

double max_point_speed(const RobotModel& model, const LinkFrames& frames, const JointVector& qd) {
  ArmCapsules caps;
  const int n = arm_capsules(model, frames, caps);
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    const int link = model.config().capsules.capsules[static_cast<std::size_t>(i)].link;
    const Capsule& c = caps[static_cast<std::size_t>(i)];
    v = std::max(v, (point_jacobian3(frames, link, c.a_base_m) * qd).norm());
    v = std::max(v, (point_jacobian3(frames, link, c.b_base_m) * qd).norm());
  }
  return v;
}

JointVector limit_velocity(const RobotModel& model, const LinkFrames& frames, const JointVector& q,
                           JointVector qd, double v_max_mps, double dt_s) {
  const JointLimits& lim = model.limits();
  const double margin = model.config().ik.joint_limit_margin_rad;
  for (int j = 0; j < kArmJoints; ++j) {
    // Towards a position limit no faster than the joint can still brake before it (at 90 % of
    // qdd_max, so that the 4 ms steps of the braking fit): a joint stopped only when its next
    // step would cross the limit asks the drive for an instant stop (a following error).
    const double a = 0.9 * lim.qdd_max_radps2(j);
    const double room_hi = std::max(0.0, lim.q_max_rad(j) - margin - q(j));
    const double room_lo = std::max(0.0, q(j) - lim.q_min_rad(j) - margin);
    qd(j) = std::clamp(qd(j), -std::sqrt(2.0 * a * room_lo), std::sqrt(2.0 * a * room_hi));
    const double next = q(j) + qd(j) * dt_s;
    if ((next > lim.q_max_rad(j) - margin && qd(j) > 0) ||
        (next < lim.q_min_rad(j) + margin && qd(j) < 0)) {
      qd(j) = 0.0;
    }
  }
  double scale = 1.0;
  for (int j = 0; j < kArmJoints; ++j) {
    if (std::abs(qd(j)) > lim.qd_max_radps(j)) {
      scale = std::min(scale, lim.qd_max_radps(j) / std::abs(qd(j)));
    }
  }
  qd *= scale;
  const double v = max_point_speed(model, frames, qd);
  if (v > v_max_mps) qd *= v_max_mps / v;
  return qd;
}

JointVector decelerate(const RobotModel& model, const JointVector& qd_last, double dt_s) {
  JointVector qd = qd_last;
  for (int j = 0; j < kArmJoints; ++j) {
    const double dv = model.limits().qdd_max_radps2(j) * dt_s;
    qd(j) = std::abs(qd(j)) <= dv ? 0.0 : qd(j) - std::copysign(dv, qd(j));
  }
  return qd;
}

Eigen::Matrix<double, 6, 1> attraction(const Eigen::Isometry3d& flange, const PoseTarget& target,
                                       double k_p, double k_o, double v_cap_mps) {
  Eigen::Matrix<double, 6, 1> x;
  Eigen::Vector3d v = target.v_base_mps + k_p * (target.p_base_m - flange.translation());
  const double n = v.norm();
  if (n > v_cap_mps) v *= v_cap_mps / n;
  x.head<3>() = v;
  x.tail<3>() = target.w_base_radps +
                k_o * orientation_error(target.r_base, Eigen::Quaterniond(flange.rotation()));
  return x;
}

PlanStep finish_step(const PlanInput& in, PlannerState& state, const LinkFrames& frames,
                     const JointVector& qd_in, PlanStep step) {
  const RobotModel& model = *in.scene.model;
  const SafetyConfig& safety = state.safety();
  const JointVector& q = in.scene.q_rad;
  // What the arm can do (joint speed and acceleration), then the guard: the last word is safety's.
  // The guard judges set-points the drives can follow from the last velocity: whatever it cuts,
  // the arm cannot brake harder than qdd_max (a set-point asking for more trips the drives'
  // following-error window instead of stopping sooner).
  JointVector q_next;
  const JointVector qd = limit_joint_motion(
      model.limits(), q, state.last_qd_radps,
      limit_velocity(model, frames, q, qd_in, safety.params.v_r_max_mps, in.dt_s), in.dt_s, q_next);
  const Situation& s = in.situation;
  if (s.present && s.separation_m < safety.params.d_hr_min_m) {
    // The person is inside D_HR_min (walked in: the guard keeps the arm from moving in): a
    // protective stop. No retreat on an estimate that lags the person by a frame or more (in
    // the simulated cell such retreats closed in on the true person more often than braking):
    // the arm brakes at the drives' limits and holds until the separation is back (ISO/TS 15066
    // speed and separation monitoring).
    const JointVector qd_out = decelerate(model, state.last_qd_radps, in.dt_s);
    const JointLimits& lim = model.limits();
    step.q_next_rad = (q + qd_out * in.dt_s).cwiseMax(lim.q_min_rad).cwiseMin(lim.q_max_rad);
    step.guard_scale = 0.0;
    step.guard_limited = true;
  } else {
    const GuardResult g = guard_reachable_step(model, safety.separation, q, qd, state.last_qd_radps,
                                               in.dt_s, s.obstacle, safety.params.d_hr_min_m);
    step.q_next_rad = g.q_next_rad;
    step.guard_scale = g.scale;
    step.guard_limited = g.limited;
  }
  step.qd_radps = (step.q_next_rad - q) / in.dt_s;
  step.max_point_speed_mps = max_point_speed(model, frames, step.qd_radps);
  step.separation_m = in.situation.separation_m;
  step.protective_distance_m = in.situation.protective.total_m;
  step.replans = state.replans;
  state.last_qd_radps = step.qd_radps;
  return step;
}

}  // namespace aca::planning
