#include "firmware/safety/separation_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aca {
namespace {

constexpr int kBisections = 6;  // step resolution 1/64

// Fastest point of the arm's capsules (their end points bound it: rigid links) at q, qd.
double arm_point_speed(const RobotModel& model, const LinkFrames& frames, const ArmCapsules& caps,
                       int n, const JointVector& qd) {
  double v = 0.0;
  Jacobian6 j;
  for (int i = 0; i < n; ++i) {
    const int link = model.config().capsules.capsules[static_cast<std::size_t>(i)].link;
    for (const Eigen::Vector3d* p : {&caps[static_cast<std::size_t>(i)].a_base_m,
                                     &caps[static_cast<std::size_t>(i)].b_base_m}) {
      point_jacobian(frames, link, *p, j);
      v = std::max(v, (j.topRows<3>() * qd).norm());
    }
  }
  return v;
}

// The tracked person alone: cylinders and depth point.
double tracked_separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  double d = std::numeric_limits<double>::infinity();
  if (human.cylinders != nullptr) {
    for (int i = 0; i < n; ++i) {
      d = std::min(
          d, closest_to_capsule(caps[static_cast<std::size_t>(i)], *human.cylinders).distance_m);
    }
  }
  if (human.has_depth_point) {
    d = std::min(d, depth_point_distance(caps, n, human.depth_point_base_m).distance_m);
  }
  return d;
}

double untracked_separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  if (!human.has_untracked_point) return std::numeric_limits<double>::infinity();
  return depth_point_distance(caps, n, human.untracked_point_base_m).distance_m;
}

double separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  return std::min(tracked_separation(caps, n, human), untracked_separation(caps, n, human));
}

struct Margins {
  double plain_m;  // separation at q
  double grown_m;  // minus how far the people and the arm may still move
};

Margins margins(const RobotModel& model, const JointVector& q, const JointVector& qd,
                const HumanObstacle& human, double t_react_s) {
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  ArmCapsules caps;
  const int n = arm_capsules(model, frames, caps);
  const double t_stop = stopping_time_s(model.limits(), qd);
  const double v_arm = arm_point_speed(model, frames, caps, n, qd);
  const double t_human = t_react_s + t_stop;
  const double grow_arm = v_arm * (t_react_s + 0.5 * t_stop);
  const double tracked = tracked_separation(caps, n, human);
  const double untracked = untracked_separation(caps, n, human);
  const double tracked_grown =
      tracked - human.max_speed_mps * t_human - human.position_uncertainty_m;
  const double untracked_grown = untracked - human.untracked_speed_mps * t_human;
  return {std::min(tracked, untracked), std::min(tracked_grown, untracked_grown) - grow_arm};
}

}  // namespace

double stopping_time_s(const JointLimits& limits, const JointVector& qd) {
  return (qd.cwiseAbs().array() / limits.qdd_max_radps2.array()).maxCoeff();
}

ProtectiveSeparation protective_separation(const SeparationConfig& c, double v_h_tracked,
                                           double v_r, double t_stop_s, double sigma_m) {
  ProtectiveSeparation p;
  p.t_react_s = c.cycle_s + c.sensor_latency_s;
  p.t_stop_s = t_stop_s;
  p.v_h_mps =
      c.use_tracked_human_speed ? std::max(v_h_tracked, c.min_human_speed_mps) : c.human_speed_mps;
  p.v_r_mps = std::max(v_r, 0.0);
  p.s_h_m = p.v_h_mps * (p.t_react_s + p.t_stop_s);
  p.s_r_m = p.v_r_mps * p.t_react_s;
  p.s_s_m = 0.5 * p.v_r_mps * p.t_stop_s;
  p.c_m = c.intrusion_c_m;
  p.z_d_m = std::max(c.z_d_sigma * sigma_m, c.z_d_min_m);
  p.z_r_m = c.z_r_m;
  p.total_m = p.s_h_m + p.s_r_m + p.s_s_m + p.c_m + p.z_d_m + p.z_r_m;
  return p;
}

double arm_separation(const RobotModel& model, const JointVector& q, const HumanObstacle& human) {
  if (!human.present) return std::numeric_limits<double>::infinity();
  ArmCapsules caps;
  const int n = arm_capsules(model, q, caps);
  return separation(caps, n, human);
}

namespace {

// The bisection shared by both guards: `step(scale, q_next, qd_next)` gives the candidate set-point
// and velocity for a scale of the planner's step; the longest passing scale wins, 0 when none.
template <typename Step>
GuardResult bisect_guard(const RobotModel& model, const JointVector& q, const JointVector& qd,
                         const HumanObstacle& human, double d_min_m, double t_react_s,
                         Step&& step) {
  GuardResult g;
  JointVector qd_next;
  step(1.0, g.q_next_rad, qd_next);
  if (!human.present) {
    g.margin_now_m = g.margin_next_m = std::numeric_limits<double>::infinity();
    return g;
  }
  // The present configuration with the commanded speed (what happens if nothing changes).
  const Margins now = margins(model, q, qd, human, t_react_s);
  g.margin_now_m = now.grown_m;
  const auto passes = [&](double scale, double& margin) {
    JointVector q_c, qd_c;
    step(scale, q_c, qd_c);
    const Margins m = margins(model, q_c, qd_c, human, t_react_s);
    margin = m.grown_m;
    // Safe with everything grown, or a step that increases the plain separation (retreat).
    return m.grown_m >= d_min_m || (scale > 0.0 && m.plain_m > now.plain_m);
  };
  if (passes(1.0, g.margin_next_m)) return g;
  double lo = 0.0, hi = 1.0, lo_margin = g.margin_now_m;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    double m = 0.0;
    if (passes(mid, m)) {
      lo = mid;
      lo_margin = m;
    } else {
      hi = mid;
    }
  }
  g.scale = lo;
  g.limited = true;
  g.margin_next_m = lo_margin;
  step(lo, g.q_next_rad, qd_next);
  return g;
}

}  // namespace

GuardResult guard_step(const RobotModel& model, const JointVector& q, const JointVector& q_next,
                       const JointVector& qd, const HumanObstacle& human, double d_min_m,
                       double t_react_s) {
  return bisect_guard(model, q, qd, human, d_min_m, t_react_s,
                      [&](double scale, JointVector& q_c, JointVector& qd_c) {
                        q_c = q + scale * (q_next - q);
                        qd_c = scale * qd;
                      });
}

JointVector reachable_velocity(const JointLimits& limits, const JointVector& qd_last,
                               const JointVector& qd, double dt_s) {
  const JointVector dv = limits.qdd_max_radps2 * dt_s;
  return qd.cwiseMax(qd_last - dv).cwiseMin(qd_last + dv);
}

bool braking_at_limits(const JointLimits& limits, const JointVector& qd_last, const JointVector& qd,
                       double dt_s) {
  for (int j = 0; j < kArmJoints; ++j) {
    const double v0 = qd_last(j), v1 = qd(j);
    const double dv = limits.qdd_max_radps2(j) * dt_s;
    const bool slowing = std::abs(v1) <= std::abs(v0) && v0 * v1 >= 0.0;
    const bool at_limit = std::abs(v1) < 1e-12 || std::abs(std::abs(v0) - std::abs(v1) - dv) < 1e-9;
    if (!slowing || !at_limit) return false;
  }
  return true;
}

GuardResult guard_reachable_step(const RobotModel& model, const JointVector& q,
                                 const JointVector& qd, const JointVector& qd_last, double dt_s,
                                 const HumanObstacle& human, double d_min_m, double t_react_s) {
  const JointLimits& lim = model.limits();
  GuardResult g =
      bisect_guard(model, q, qd, human, d_min_m, t_react_s,
                   [&](double scale, JointVector& q_c, JointVector& qd_c) {
                     qd_c = reachable_velocity(lim, qd_last, scale * qd, dt_s);
                     q_c = (q + qd_c * dt_s).cwiseMax(lim.q_min_rad).cwiseMin(lim.q_max_rad);
                   });
  return g;
}

double bone_sigma_m(const std::array<Eigen::Matrix3d, kJointCount>& cov, int bone) {
  const auto child = static_cast<std::size_t>(bone + 1);
  const auto parent = static_cast<std::size_t>(kJointParent[child]);
  const double v = std::max(cov[parent].diagonal().maxCoeff(), cov[child].diagonal().maxCoeff());
  return std::sqrt(std::max(v, 0.0));
}

}  // namespace aca
