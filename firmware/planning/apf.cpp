// The paper's planner: per rule-table action, an artificial-potential-field step at several
// control points of the arm (the closest point of every link capsule to the active obstacles).
//
//   qd = J_ee#_W x_att + sum_i J_i# (m_i n_i)           attraction + repulsion (DLS inverses)
//   then, for every active control point (d_i < D_obs), eq. 22 made a velocity damper:
//       n_i^T J_i qd >= v_obs,i . n_i - k (d_i - d_safe)
//   enforced by cyclic projection (Kaczmarz sweeps) onto the half-spaces in joint space. A
//   residual after the sweeps means the constraints conflict: every direction is blocked.
// Local minima (no progress towards the target for lm_window_s while repelled) are escaped by a
// tangential component (goal direction minus its part along the nearest obstacle normal), kept
// fixed for escape_s so that it cannot oscillate; no progress for blocked_after_s = blocked.
#include <algorithm>
#include <cmath>

#include "firmware/planning/obstacles.hpp"
#include "firmware/planning/plan_common.hpp"
#include "firmware/planning/strategies.hpp"

namespace aca::planning {
namespace {

using Row6 = Eigen::Matrix<double, 1, kArmJoints>;
using Twist = Eigen::Matrix<double, 6, 1>;

struct ApfOutcome {
  JointVector qd = JointVector::Zero();
  bool infeasible = false;
  bool repulsion = false;
  int active = 0;
  double progress_mps = 0.0;  // flange velocity along the goal direction
  Eigen::Vector3d nearest_n = Eigen::Vector3d::UnitZ();
};

// The linearised constraints of eq. 22, a_k qd >= b_k, at most kMaxConstraints (the nearest).
constexpr int kMaxConstraints = 24;
struct Constraints {
  std::array<Row6, kMaxConstraints> a{};
  std::array<double, kMaxConstraints> b{}, d{};
  int m = 0;

  void add(const Row6& row, double bound, double distance) {
    int k = m;
    if (m == kMaxConstraints) {  // full: replace the farthest if this one is nearer
      k = static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
      if (d[static_cast<std::size_t>(k)] <= distance) return;
    } else {
      ++m;
    }
    a[static_cast<std::size_t>(k)] = row;
    b[static_cast<std::size_t>(k)] = bound;
    d[static_cast<std::size_t>(k)] = distance;
  }
  // Cyclic projection onto the half-spaces (Kaczmarz sweeps).
  void project(int sweeps, JointVector& qd) const {
    for (int s = 0; s < sweeps; ++s) {
      for (int k = 0; k < m; ++k) {
        const auto i = static_cast<std::size_t>(k);
        const double r = b[i] - a[i].dot(qd.transpose());
        const double n2 = a[i].squaredNorm();
        if (r > 0.0 && n2 > 1e-12) qd += a[i].transpose() * (r / n2);
      }
    }
  }
  double residual(const JointVector& qd) const {
    double r = 0.0;
    for (int k = 0; k < m; ++k) {
      const auto i = static_cast<std::size_t>(k);
      r = std::max(r, b[i] - a[i].dot(qd.transpose()));
    }
    return r;
  }
};

ApfOutcome apf_velocity(const RobotModel& model, const LinkFrames& frames, const Obstacles& obs,
                        const Twist& x_att, const ApfConfig& cfg, const Eigen::Vector3d& goal_dir) {
  ApfOutcome out;
  Jacobian6 j_ee;
  point_jacobian(frames, kFlangeLink, frames[kFlangeLink].translation(), j_ee);
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Ones();
  w.tail<3>().setConstant(cfg.orientation_weight);
  const Jacobian6 wj = w.asDiagonal() * j_ee;
  const Twist wx = w.asDiagonal() * x_att;
  JointVector qd = dls<6>(wj, wx, cfg.damping);

  ArmCapsules caps;
  const int n = arm_capsules(model, frames, caps);
  Constraints c;
  double nearest = 1e9;
  JointVector qd_rep = JointVector::Zero();
  const double inv_span = 1.0 / cfg.d_safe_m - 1.0 / cfg.d_obs_m;
  // Every (capsule, obstacle) pair inside D_obs is a control point: two obstacles on opposite
  // sides of one link are two constraints (and may leave no feasible direction).
  for (int i = 0; i < n; ++i) {
    const int link = model.config().capsules.capsules[static_cast<std::size_t>(i)].link;
    for (int k = 0; k < obs.count; ++k) {
      const Contact ct = contact(caps[static_cast<std::size_t>(i)], obs, k);
      if (ct.distance_m >= cfg.d_obs_m) continue;
      const Eigen::Matrix<double, 3, kArmJoints> j =
          point_jacobian3(frames, link, ct.p_robot_base_m);
      const double d = std::max(ct.distance_m, 1e-3);
      // Khatib-like 1/d profile at velocity level: 0 at D_obs, repulse_max at d_safe, capped.
      const double mag =
          cfg.repulse_max_mps * std::clamp((1.0 / d - 1.0 / cfg.d_obs_m) / inv_span, 0.0, 1.5);
      qd_rep += dls<3>(j, Eigen::Vector3d(mag * ct.n_base), cfg.damping);
      c.add(ct.n_base.transpose() * j,
            ct.v_obstacle_base_mps.dot(ct.n_base) -
                cfg.damper_gain_per_s * (ct.distance_m - cfg.d_safe_m),
            ct.distance_m);
      if (ct.distance_m < nearest) nearest = ct.distance_m, out.nearest_n = ct.n_base;
    }
  }
  qd += qd_rep;
  c.project(cfg.projection_sweeps, qd);
  const double residual = c.residual(qd);
  out.qd = qd;
  out.active = c.m;
  out.repulsion = c.m > 0;
  out.infeasible = residual > cfg.constraint_tolerance_mps;
  out.progress_mps = (j_ee.topRows<3>() * qd).dot(goal_dir);
  return out;
}

Eigen::Vector3d tangent(const Eigen::Vector3d& goal_dir, const Eigen::Vector3d& n) {
  Eigen::Vector3d t = goal_dir - goal_dir.dot(n) * n;
  if (t.norm() < 0.1) t = n.cross(Eigen::Vector3d::UnitZ());
  if (t.norm() < 0.1) t = n.cross(Eigen::Vector3d::UnitX());
  return t.normalized();
}

bool avoiding(AvoidAction a) {
  return a == AvoidAction::kKeepAway || a == AvoidAction::kBypassSphere ||
         a == AvoidAction::kBypassBody;
}

// The governing tracked person's body (or his sphere) and the other tracked person's body.
Obstacles active_obstacles(const PlanInput& in, const PlannerState& st, bool sphere) {
  const HumanEstimate* h = in.situation.human;
  const HumanEstimate* other = in.situation.other_human;
  Obstacles o;
  if (h != nullptr && h->tracked) {
    if (sphere && in.situation.pair.valid) {
      const ApfConfig& cfg = st.planning().apf;
      const SphereReach reach{cfg.sphere_min_speed_mps, st.safety().params.v_h_danger_mps,
                              cfg.sphere_horizon_s};
      o = sphere_obstacle(human_bounding_sphere(*h, in.situation.pair.bone, reach,
                                                in.situation.decision_velocity_base_mps));
    } else {
      o = body_obstacles(*h);
    }
  }
  if (other != nullptr && other->tracked) add_body(*other, o);
  return o;
}

// APF towards the target around `obs`, with local-minimum escape; sets step flags.
JointVector bypass(const PlanInput& in, PlannerState& st, const LinkFrames& frames,
                   const Obstacles& obs, double v_cap, double k_p, PlanStep& step) {
  const ApfConfig& cfg = st.planning().apf;
  const Eigen::Isometry3d& flange = frames[kFlangeLink];
  const Eigen::Vector3d goal = in.target.p_base_m - flange.translation();
  const double g = goal.norm();
  const Eigen::Vector3d goal_dir = g > 1e-9 ? Eigen::Vector3d(goal / g) : Eigen::Vector3d::Zero();
  if (g < st.best_goal_distance_m - cfg.lm_progress_m || g <= cfg.goal_tolerance_m) {
    st.best_goal_distance_m = g;
    st.best_goal_time_s = in.now_s;
    st.stuck_since_s = -1.0;
  }
  const bool stuck = g > cfg.goal_tolerance_m && in.now_s - st.best_goal_time_s > cfg.lm_window_s;
  if (stuck && st.stuck_since_s < 0.0) st.stuck_since_s = in.now_s;
  if (stuck && !st.escaping) {
    st.escaping = true;
    st.escape_start_s = in.now_s;
    st.escape_direction_base = tangent(goal_dir, st.last_normal_base);
    ++st.replans;  // a sub-path around the obstacle
  }
  if (st.escaping && in.now_s - st.escape_start_s > cfg.escape_s) {
    st.escaping = false;
    st.best_goal_distance_m = g;  // judge progress afresh after the escape
    st.best_goal_time_s = in.now_s;
  }
  Twist x = attraction(flange, in.target, k_p, cfg.orient_gain_per_s, v_cap);
  if (st.escaping) x.head<3>() += cfg.tangential_speed_mps * st.escape_direction_base;
  const ApfOutcome o = apf_velocity(*in.scene.model, frames, obs, x, cfg, goal_dir);
  if (o.repulsion) st.last_normal_base = o.nearest_n;
  st.blocked = o.infeasible ||
               (st.stuck_since_s >= 0.0 && in.now_s - st.stuck_since_s > cfg.blocked_after_s);
  step.local_minimum = st.escaping;
  step.repulsion_active = o.repulsion;
  step.active_constraints = o.active;
  step.blocked = st.blocked;
  return o.qd;
}

// Case 1 (Fig. 7): the closest robot point moves away along the human-robot line at the human's
// approach component (plus a push back out when inside d_safe): the whole step while he comes on.
// Once he does not (KEEP_AWAY is held for its dwell, and for a person who hovers about
// v_H_danger it is held on and on), that retreat is to stand still; the working path goes on
// instead in what "no closer along that line" leaves free (the path step with its part along
// that line taken out), and the guard scales or stops it like any step. (Standing still made
// KEEP_AWAY a stop: a person hovering at v_H_danger held the arm for most of a 20 s run.) The
// path step joins only then: added to a retreat, the joints' speed and acceleration limits
// scaled the sum, and the retreat fell to a fifth of his approach component.
JointVector keep_away(const PlanInput& in, const PlannerState& st, const LinkFrames& frames) {
  const ApfConfig& cfg = st.planning().apf;
  const Situation& s = in.situation;
  Eigen::Vector3d n = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  int link = -1;
  double d = 1e9;
  if (s.pair.valid) {
    n = s.pair.n_base, p = s.pair.p_robot_base_m, link = s.pair.link, d = s.pair.distance_m;
  }
  const auto closer_point = [&](const DepthPointPair& pair, const Eigen::Vector3d& point_base_m) {
    if (!pair.valid || pair.distance_m >= d) return;
    p = pair.p_robot_base_m;
    n = (p - point_base_m).normalized();
    link = in.scene.model->config().capsules.capsules[static_cast<std::size_t>(pair.capsule)].link;
    d = pair.distance_m;
  };
  closer_point(s.depth, s.obstacle.depth_point_base_m);
  // The nearest untracked person; the guard keeps the step off every other one.
  if (s.untracked_slot >= 0) {
    closer_point(s.untracked, s.obstacle.untracked[s.untracked_slot].p_base_m);
  }
  if (link < 0) return JointVector::Zero();
  const double speed = std::max(0.0, s.approach_speed_mps) +
                       cfg.keep_away_gain_per_s * std::max(0.0, cfg.d_safe_m - d);
  const Eigen::Matrix<double, 3, kArmJoints> j = point_jacobian3(frames, link, p);
  if (speed > 0.0) return dls<3>(j, Eigen::Vector3d(speed * n), cfg.damping);
  const JointVector task = ik_step(*in.scene.model, in.scene.q_rad, in.target, in.dt_s).qd_radps;
  const Row6 away = n.transpose() * j;
  const Eigen::Matrix<double, 1, 1> along(away.dot(task.transpose()));
  return task - dls<1>(away, along, cfg.damping);
}

}  // namespace

PlanStep apf_step(const PlanInput& in, PlannerState& st) {
  const RobotModel& model = *in.scene.model;
  const ApfConfig& cfg = st.planning().apf;
  LinkFrames frames;
  forward_kinematics(model, in.scene.q_rad, frames);
  if (in.action != st.last_action) {
    if (avoiding(in.action)) ++st.replans;  // a new avoidance action / new path
    st.last_action = in.action;
    st.escaping = false;
    st.best_goal_distance_m = 1e9;
    st.best_goal_time_s = in.now_s;
    st.stuck_since_s = -1.0;
  }
  PlanStep step;
  JointVector qd = JointVector::Zero();
  const double v_max = st.safety().params.v_r_max_mps;
  switch (in.action) {
    case AvoidAction::kContinue:
      st.blocked = false;
      qd = ik_step(model, in.scene.q_rad, in.target, in.dt_s).qd_radps;
      break;
    case AvoidAction::kKeepAway:
      st.blocked = false;
      qd = keep_away(in, st, frames);
      break;
    case AvoidAction::kBypassSphere:
      qd = bypass(in, st, frames, active_obstacles(in, st, true), v_max, cfg.attract_gain_per_s,
                  step);
      break;
    case AvoidAction::kBypassBody:
      qd = bypass(in, st, frames, active_obstacles(in, st, false), v_max, cfg.attract_gain_per_s,
                  step);
      break;
    case AvoidAction::kReturn:
      qd = bypass(in, st, frames, active_obstacles(in, st, false), cfg.return_speed_mps,
                  cfg.return_gain_per_s, step);
      break;
    case AvoidAction::kStop: {
      // Probe the bypass the rule table would return to (no local-minimum clock: the arm stands
      // still) to learn whether a way has opened; hold meanwhile. Probing the body while the
      // rule table would go back to the larger sphere released STOP into a bypass that was
      // blocked at once: STOP and BYPASS_SPHERE chattered every dwell time.
      const Eigen::Vector3d goal = in.target.p_base_m - frames[kFlangeLink].translation();
      const Eigen::Vector3d goal_dir =
          goal.norm() > 1e-9 ? Eigen::Vector3d(goal.normalized()) : Eigen::Vector3d::Zero();
      const Twist x = attraction(frames[kFlangeLink], in.target, cfg.attract_gain_per_s,
                                 cfg.orient_gain_per_s, v_max);
      const bool moving =
          in.situation.decision_human_speed_mps >= st.safety().rules.static_speed_mps;
      const ApfOutcome o =
          apf_velocity(model, frames, active_obstacles(in, st, moving), x, cfg, goal_dir);
      st.blocked = o.infeasible || (o.repulsion && goal.norm() > cfg.goal_tolerance_m &&
                                    o.progress_mps < cfg.stop_release_progress_mps);
      step.blocked = st.blocked;
      step.repulsion_active = o.repulsion;
      step.active_constraints = o.active;
      qd = decelerate(model, st.last_qd_radps, in.dt_s);
      break;
    }
  }
  return finish_step(in, st, frames, qd, step);
}

}  // namespace aca::planning
