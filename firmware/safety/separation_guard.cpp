#include "firmware/safety/separation_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware/safety/segment_distance.hpp"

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

// One tracked person alone: cylinders and depth point.
double body_separation(const ArmCapsules& caps, int n, const BodyCylinders* cylinders,
                       bool has_depth_point, const Eigen::Vector3d& depth_point_base_m) {
  double d = std::numeric_limits<double>::infinity();
  if (cylinders != nullptr) {
    for (int i = 0; i < n; ++i) {
      d = std::min(d, closest_to_capsule(caps[static_cast<std::size_t>(i)], *cylinders).distance_m);
    }
  }
  if (has_depth_point) {
    d = std::min(d, depth_point_distance(caps, n, depth_point_base_m).distance_m);
  }
  return d;
}

double tracked_separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  return body_separation(caps, n, human.cylinders, human.has_depth_point, human.depth_point_base_m);
}

double second_separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  return body_separation(caps, n, human.second.cylinders, human.second.has_depth_point,
                         human.second.depth_point_base_m);
}

// Each untracked person's separation minus his own S_p part that differs (Z_d); the smallest.
double untracked_grown(const ArmCapsules& caps, int n, const HumanObstacle& human,
                       double& plain_m) {
  double grown = std::numeric_limits<double>::infinity();
  for (const UntrackedPoint& u : human.untracked) {
    const double d = depth_point_distance(caps, n, u.p_base_m).distance_m;
    plain_m = std::min(plain_m, d);
    grown = std::min(grown, d - u.z_d_m);
  }
  return grown;
}

double separation(const ArmCapsules& caps, int n, const HumanObstacle& human) {
  double d = std::min(tracked_separation(caps, n, human), second_separation(caps, n, human));
  untracked_grown(caps, n, human, d);
  return d;
}

struct Margins {
  double plain_m = 0.0;  // separation at q
  double grown_m = 0.0;  // separation minus S_p, the worst person
  // What a retreat is judged on: the arm there, and each person's S_p (an untracked one's is
  // sp_untracked_m + his Z_d).
  ArmCapsules caps{};
  int n = 0;
  double sp_tracked_m = 0.0, sp_second_m = 0.0, sp_untracked_m = 0.0;
  // How far an untracked person may be from his reading: it is a reaction time old and has no
  // velocity (v_h T_r, plus his own Z_d).
  double untracked_reach_m = 0.0;
};

double point_to_capsule_m(const Capsule& c, const Eigen::Vector3d& p) {
  const double t = closest_parameter(c.a_base_m, c.b_base_m, p);
  return (p - (c.a_base_m + t * (c.b_base_m - c.a_base_m))).norm() - c.radius_m;
}

// Whether one link keeps its distance to every body part (or point) within its zone; any_near
// is set when one is within it.
bool link_keeps(const Capsule& c0, const Capsule& c1, const Margins& now,
                const HumanObstacle& human, double d_min, bool& any_near) {
  const auto keeps = [&any_near](double before, double after, double zone) {
    if (before >= zone) return true;
    any_near = true;
    return after >= before - 1e-12;
  };
  // Each tracked person (of two) with his own zone.
  const auto body_keeps = [&](const BodyCylinders* cylinders, bool has_point,
                              const Eigen::Vector3d& point, double zone) {
    if (cylinders != nullptr) {
      for (const BodyCylinder& part : *cylinders) {
        if (!keeps(capsule_distance(c0, part).distance_m, capsule_distance(c1, part).distance_m,
                   zone)) {
          return false;
        }
      }
    }
    return !has_point || keeps(point_to_capsule_m(c0, point), point_to_capsule_m(c1, point), zone);
  };
  if (!body_keeps(human.cylinders, human.has_depth_point, human.depth_point_base_m,
                  d_min + now.sp_tracked_m) ||
      !body_keeps(human.second.cylinders, human.second.has_depth_point,
                  human.second.depth_point_base_m, d_min + now.sp_second_m)) {
    return false;
  }
  // Every untracked person in reach: a retreat from the nearest may close on another. Within
  // his reach of the link no step is a retreat: he may be on any side of his old reading, and a
  // step away from it can close on him where he is now (depth suite run 14, Flacco: 3 cycles).
  for (const UntrackedPoint& u : human.untracked) {
    const double before = point_to_capsule_m(c0, u.p_base_m);
    if (before < now.untracked_reach_m + u.z_d_m) return false;
    if (!keeps(before, point_to_capsule_m(c1, u.p_base_m), d_min + now.sp_untracked_m + u.z_d_m)) {
      return false;
    }
  }
  return true;
}

// A retreat: no link comes closer to any body part (or point) that is within d_min + S_p of it,
// not only to the nearest one. The estimate lags the person, so the part the arm seems to
// retreat from may not be the one it is nearest to in truth; a step that approaches none of the
// parts in reach approaches none of them.
bool retreats(const Margins& now, const Margins& next, const HumanObstacle& human, double d_min) {
  bool any_near = false;
  for (int i = 0; i < now.n; ++i) {
    if (!link_keeps(now.caps[static_cast<std::size_t>(i)], next.caps[static_cast<std::size_t>(i)],
                    now, human, d_min, any_near)) {
      return false;
    }
  }
  return any_near && next.plain_m > now.plain_m;
}

// Each person's separation minus its S_p at (q, qd): v_r = the arm's fastest capsule point
// (every link must stop short of every person), T_s from qd. The untracked share one S_p but
// their Z_d (added per person).
Margins margins(const RobotModel& model, const SeparationConfig& config, const JointVector& q,
                const JointVector& qd, const HumanObstacle& human) {
  Margins m;
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  m.n = arm_capsules(model, frames, m.caps);
  const double t_stop = stopping_time_s(config.stop_decel_radps2, qd);
  const double v_arm = arm_point_speed(model, frames, m.caps, m.n, qd);
  const double tracked = tracked_separation(m.caps, m.n, human);
  const double second = second_separation(m.caps, m.n, human);
  const SeparationConfig lagged = second_track_config(config);
  m.sp_tracked_m = protective_separation(human.lagged ? lagged : config, human.v_h_mps, v_arm,
                                         t_stop, human.z_d_m)
                       .total_m;
  m.sp_second_m = protective_separation(human.second.lagged ? lagged : config, human.second.v_h_mps,
                                        v_arm, t_stop, human.second.z_d_m)
                      .total_m;
  m.sp_untracked_m =
      protective_separation(config, human.untracked_v_h_mps, v_arm, t_stop, 0.0).total_m;
  m.untracked_reach_m = std::max(human.untracked_v_h_mps, 0.0) * reaction_time_s(config);
  m.plain_m = std::min(tracked, second);
  const double untracked = untracked_grown(m.caps, m.n, human, m.plain_m);
  m.grown_m =
      std::min({tracked - m.sp_tracked_m, second - m.sp_second_m, untracked - m.sp_untracked_m});
  return m;
}

}  // namespace

SeparationConfig second_track_config(const SeparationConfig& config) {
  SeparationConfig c = config;
  c.reaction_cycles += kSecondTrackLagCycles;
  c.dropout_gap_s += kSecondTrackLagCycles * c.cycle_s;
  return c;
}

double reaction_time_s(const SeparationConfig& c) {
  return c.sensor_latency_s + c.perception_s + c.reaction_cycles * c.cycle_s + c.bus_s;
}

double stopping_time_s(const JointVector& stop_decel_radps2, const JointVector& qd) {
  return (qd.cwiseAbs().array() / stop_decel_radps2.array()).maxCoeff();
}

const char* human_speed_source_name(HumanSpeedSource s) {
  switch (s) {
    case HumanSpeedSource::kTracked:
      return "tracked";
    case HumanSpeedSource::kUntracked:
      return "untracked";
    case HumanSpeedSource::kFirstFrames:
      return "first_frames";
    case HumanSpeedSource::kDropout:
      return "dropout";
    case HumanSpeedSource::kInconsistent:
      return "inconsistent";
  }
  return "?";
}

HumanSpeedSource track_trust(const SeparationConfig& c, const HumanEstimate* h) {
  if (h == nullptr || !h->tracked) return HumanSpeedSource::kUntracked;
  if (h->consecutive_updates < c.confirm_frames) return HumanSpeedSource::kFirstFrames;
  const double age_s = to_seconds(h->time_ns - h->measurement_time_ns);
  if (age_s > c.sensor_latency_s + c.perception_s + c.dropout_gap_s) {
    return HumanSpeedSource::kDropout;
  }
  if (h->last_gated_joints > 0 || h->last_nis_per_dof > c.max_nis_per_dof) {
    return HumanSpeedSource::kInconsistent;
  }
  return HumanSpeedSource::kTracked;
}

double tracked_speed_towards_mps(const ArmCapsules& caps, int n, const HumanEstimate& h,
                                 double sigma_k, double design_speed_mps) {
  double v = 0.0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = h.joint_base_m[j];
    const DepthPointPair near = depth_point_distance(caps, n, p);
    if (!near.valid) continue;
    const Eigen::Vector3d to_arm = near.p_robot_base_m - p;
    const double len = to_arm.norm();
    const Eigen::Matrix3d& cov = h.velocity_cov_base_m2ps2[j];
    double towards = 0.0, sd = 0.0;
    if (len > 1e-9) {
      const Eigen::Vector3d u = to_arm / len;
      towards = h.velocity_base_mps[j].dot(u);
      sd = std::sqrt(std::max(0.0, u.dot(cov * u)));
    } else {  // on the arm's surface: any direction is towards it
      towards = h.velocity_base_mps[j].norm();
      sd = std::sqrt(std::max(0.0, cov.diagonal().maxCoeff()));
    }
    v = std::max(v, std::max(towards, std::min(towards + sigma_k * sd, design_speed_mps)));
  }
  return v;
}

HumanSpeed human_speed(const SeparationConfig& c, const HumanEstimate* h, const ArmCapsules& caps,
                       int n) {
  HumanSpeed s;
  s.source = track_trust(c, h);
  s.v_h_mps = s.source == HumanSpeedSource::kTracked
                  ? tracked_speed_towards_mps(caps, n, *h, c.velocity_sigma_k, c.human_speed_mps)
                  : c.human_speed_mps;
  return s;
}

double position_uncertainty_m(const SeparationConfig& c, double sigma_m) {
  return std::max(c.z_d_sigma * sigma_m, c.z_d_min_m);
}

ProtectiveSeparation protective_separation(const SeparationConfig& c, double v_h, double v_r,
                                           double t_stop_s, double z_d_m) {
  ProtectiveSeparation p;
  p.t_react_s = reaction_time_s(c);
  p.t_stop_s = t_stop_s;
  p.v_h_mps = std::max(v_h, 0.0);
  p.v_r_mps = std::max(v_r, 0.0);
  p.s_h_m = p.v_h_mps * (p.t_react_s + p.t_stop_s);
  p.s_r_m = p.v_r_mps * p.t_react_s;
  p.s_s_m = 0.5 * p.v_r_mps * p.t_stop_s;
  p.c_m = c.intrusion_c_m;
  p.z_d_m = z_d_m;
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
GuardResult bisect_guard(const RobotModel& model, const SeparationConfig& config,
                         const JointVector& q, const JointVector& qd, const HumanObstacle& human,
                         double d_min_m, Step&& step) {
  GuardResult g;
  JointVector qd_next;
  step(1.0, g.q_next_rad, qd_next);
  if (!human.present) {
    g.margin_now_m = g.margin_next_m = std::numeric_limits<double>::infinity();
    return g;
  }
  // The present configuration with the commanded speed (what happens if nothing changes).
  const Margins now = margins(model, config, q, qd, human);
  g.margin_now_m = now.grown_m;
  const auto passes = [&](double scale, double& margin) {
    JointVector q_c, qd_c;
    step(scale, q_c, qd_c);
    const Margins m = margins(model, config, q_c, qd_c, human);
    margin = m.grown_m;
    // Safe with S_p kept, or a step that approaches no body part in reach (retreat).
    return m.grown_m >= d_min_m || (scale > 0.0 && retreats(now, m, human, d_min_m));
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
  g.protective_stop = lo == 0.0;
  g.margin_next_m = lo_margin;
  step(lo, g.q_next_rad, qd_next);
  return g;
}

}  // namespace

GuardResult guard_step(const RobotModel& model, const SeparationConfig& config,
                       const JointVector& q, const JointVector& q_next, const JointVector& qd,
                       const HumanObstacle& human, double d_min_m) {
  return bisect_guard(model, config, q, qd, human, d_min_m,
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

GuardResult guard_reachable_step(const RobotModel& model, const SeparationConfig& config,
                                 const JointVector& q, const JointVector& qd,
                                 const JointVector& qd_last, double dt_s,
                                 const HumanObstacle& human, double d_min_m) {
  const JointLimits& lim = model.limits();
  GuardResult g = bisect_guard(
      model, config, q, qd, human, d_min_m, [&](double scale, JointVector& q_c, JointVector& qd_c) {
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
