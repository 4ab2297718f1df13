// The baseline: Flacco, Kroger, De Luca, Khatib, "A depth space approach to human-robot
// collision avoidance", ICRA 2012, as described in secondary sources (docs/avoidance.md lists
// where this may depart from the paper).
//
// Distances D from control points on the arm to the human (here the body cylinders and the
// nearest depth point instead of the raw depth image) give repulsive velocities of magnitude
//   v(D) = V_max / (1 + exp((|D| 2/rho - 1) alpha))
// along D/|D| (away from the obstacle), grown by the obstacle's velocity term
//   v = v(D) + gain (v(D) / V_max) max(0, v_obs . D/|D|)
// (v_obs . D/|D| > 0: the obstacle comes closer along D; docs/avoidance.md, section 4).
//  - End effector: the commanded Cartesian velocity is the attraction plus the EE's repulsive
//    velocity, realised through the flange Jacobian (DLS).
//  - Body points (the closest point of every other link capsule): their repulsion shrinks the
//    joint-velocity bounds in the directions that move the point towards the obstacle,
//    qd_max,j -> qd_max,j (1 - v(D)/V_max) for the joints j that push it closer; the commanded
//    joint velocity is clipped to the shrunken box.
// A rising edge of "repulsion active" is one new plan (Table 2's avoidance number).
#include <algorithm>
#include <cmath>

#include "firmware/planning/flacco.hpp"
#include "firmware/planning/plan_common.hpp"
#include "firmware/planning/strategies.hpp"

namespace aca {

double flacco_repulsive_magnitude(const FlaccoConfig& c, double distance_m) {
  const double d = std::max(distance_m, 0.0);
  return c.v_max_mps / (1.0 + std::exp((d * 2.0 / c.rho_m - 1.0) * c.alpha));
}

double flacco_repulsive_magnitude(const FlaccoConfig& c, double distance_m,
                                  double approach_speed_mps) {
  const double v = flacco_repulsive_magnitude(c, distance_m);
  const double risk = c.v_max_mps > 0.0 ? v / c.v_max_mps : 0.0;
  return v + c.obstacle_velocity_gain * risk * std::max(0.0, approach_speed_mps);
}

}  // namespace aca

namespace aca::planning {
namespace {

// A capsule's distance D to the people (cylinders, depth and untracked points), and its point.
struct FlaccoDistance {
  bool valid = false;
  double distance_m = 1e9;
  Eigen::Vector3d p_robot_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_hat = Eigen::Vector3d::UnitZ();  // obstacle -> robot
  double approach_speed_mps = 0.0;  // the obstacle point's velocity along d_hat (+ = closer)
};

// The tracked person's joint velocities for the obstacle-velocity term: the rule table's
// low-passed ones (the raw UKF velocities jitter by +-1 m/s, docs/avoidance.md section 1).
const JointPositions* obstacle_velocities(const HumanEstimate* human,
                                          const JointPositions* decision_velocity_base_mps) {
  if (decision_velocity_base_mps != nullptr) return decision_velocity_base_mps;
  return human != nullptr && human->tracked ? &human->velocity_base_mps : nullptr;
}

// Depth and untracked points carry no velocity: their term is zero (the separation guard grows
// an untracked person at the ISO walking speed instead).
// Both tracked people's cylinders (each with his own velocities): the nearer counts.
FlaccoDistance capsule_to_human(const Capsule& cap, const Situation& s) {
  FlaccoDistance f;
  const auto closer_body = [&](const BodyCylinders* cylinders, const JointPositions* v) {
    if (cylinders == nullptr) return;
    const HumanRobotPair p = closest_to_capsule(cap, *cylinders);
    if (p.valid && p.distance_m < f.distance_m) {
      f = {true, p.distance_m, p.p_robot_base_m, p.n_base,
           v != nullptr ? approach_speed(p, human_point_velocity(p, *v)) : 0.0};
    }
  };
  closer_body(s.obstacle.cylinders, obstacle_velocities(s.human, s.decision_velocity_base_mps));
  closer_body(s.obstacle.second.cylinders,
              obstacle_velocities(s.other_human, s.other_decision_velocity_base_mps));
  const auto closer_point = [&](bool has, const Eigen::Vector3d& point_base_m) {
    if (!has) return;
    ArmCapsules one{};
    one[0] = cap;
    const DepthPointPair d = depth_point_distance(one, 1, point_base_m);
    if (d.valid && d.distance_m < f.distance_m) {
      const Eigen::Vector3d v = d.p_robot_base_m - point_base_m;
      f = {true, d.distance_m, d.p_robot_base_m,
           v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitZ(), 0.0};
    }
  };
  closer_point(s.obstacle.has_depth_point, s.obstacle.depth_point_base_m);
  closer_point(s.obstacle.second.has_depth_point, s.obstacle.second.depth_point_base_m);
  for (const UntrackedPoint& u : s.obstacle.untracked) closer_point(true, u.p_base_m);
  return f;
}

}  // namespace

PlanStep flacco_step(const PlanInput& in, PlannerState& st) {
  const RobotModel& model = *in.scene.model;
  const FlaccoConfig& cfg = st.planning().flacco;
  const double v_max = st.safety().params.v_r_max_mps;
  LinkFrames frames;
  forward_kinematics(model, in.scene.q_rad, frames);
  ArmCapsules caps;
  const int n = arm_capsules(model, frames, caps);
  const int ee = n - 1;  // the last capsule carries the flange
  PlanStep step;

  Eigen::Matrix<double, 6, 1> x = attraction(frames[kFlangeLink], in.target, cfg.attract_gain_per_s,
                                             cfg.orient_gain_per_s, v_max);
  JointVector lo = -model.limits().qd_max_radps, hi = model.limits().qd_max_radps;
  double strongest = 0.0;
  if (in.situation.present) {
    for (int i = 0; i < n; ++i) {
      const FlaccoDistance f = capsule_to_human(caps[static_cast<std::size_t>(i)], in.situation);
      if (!f.valid) continue;
      const double v = flacco_repulsive_magnitude(cfg, f.distance_m, f.approach_speed_mps);
      strongest = std::max(strongest, v);
      if (i == ee) {
        x.head<3>() += v * f.d_hat;
        continue;
      }
      const int link = model.config().capsules.capsules[static_cast<std::size_t>(i)].link;
      const Eigen::Matrix<double, 1, kArmJoints> towards =
          -(f.d_hat.transpose() * point_jacobian3(frames, link, f.p_robot_base_m));
      const double keep = 1.0 - std::min(1.0, v / cfg.v_max_mps);
      for (int j = 0; j < kArmJoints; ++j) {
        if (towards(j) > 1e-6) hi(j) = std::min(hi(j), keep * model.limits().qd_max_radps(j));
        if (towards(j) < -1e-6) lo(j) = std::max(lo(j), -keep * model.limits().qd_max_radps(j));
      }
    }
  }
  Jacobian6 j_ee;
  point_jacobian(frames, kFlangeLink, frames[kFlangeLink].translation(), j_ee);
  JointVector qd = dls<6>(j_ee, x, cfg.damping);
  qd = qd.cwiseMax(lo).cwiseMin(hi);

  const bool active = st.flacco_active ? strongest > 0.5 * cfg.active_fraction * cfg.v_max_mps
                                       : strongest > cfg.active_fraction * cfg.v_max_mps;
  if (active && !st.flacco_active) ++st.replans;
  st.flacco_active = active;
  step.repulsion_active = active;
  return finish_step(in, st, frames, qd, step);
}

}  // namespace aca::planning
