#include "firmware/safety/situation.hpp"

#include <algorithm>
#include <limits>

#include "firmware/safety/approach_speed.hpp"
#include "firmware/safety/segment_distance.hpp"

namespace aca {
namespace {

// Smallest distance of the path ahead (swept by the flange capsule, the arm's last) to the body.
double path_clearance(const SceneInput& in, const BodyCylinders& body, double ee_radius_m) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < in.path_ahead_count; ++i) {
    const Capsule sweep{in.path_ahead_base_m[static_cast<std::size_t>(i)],
                        in.path_ahead_base_m[static_cast<std::size_t>(i + 1)], ee_radius_m};
    d = std::min(d, closest_to_capsule(sweep, body).distance_m);
  }
  return d;
}

// Every untracked person into the separation and the guard's obstacle (ISO speed, his Z_d at
// least the depth noise); the nearest one is the situation's untracked pair.
void add_untracked(const SeparationConfig& config, const SceneInput& in, const ArmCapsules& caps,
                   int n, Situation& s) {
  s.obstacle.untracked.clear();
  s.obstacle.untracked_v_h_mps = config.human_speed_mps;
  for (int i = 0; i < in.untracked.size(); ++i) {
    UntrackedPoint u = in.untracked[i];
    u.z_d_m = std::max(u.z_d_m, config.z_d_min_m);
    const DepthPointPair d = depth_point_distance(caps, n, u.p_base_m);
    if (!d.valid) continue;
    s.obstacle.untracked.add(u, d.distance_m);
    if (!s.untracked.valid || d.distance_m < s.untracked.distance_m) {
      s.untracked = d;
      s.untracked_slot = s.obstacle.untracked.size() - 1;
    }
  }
  if (s.untracked.valid) s.separation_m = std::min(s.separation_m, s.untracked.distance_m);
}

}  // namespace

SituationFacts Situation::facts(bool all_blocked, bool on_path) const {
  SituationFacts f;
  f.human_present = present;
  f.approach_speed_mps = decision_approach_speed_mps;
  f.human_speed_mps = decision_human_speed_mps;
  f.separation_m = separation_m;
  f.impedes_path = impedes_path;
  f.all_blocked = all_blocked;
  f.on_path = on_path;
  return f;
}

namespace {

// One tracked person's inputs (the first or the second track).
struct PersonInput {
  const HumanEstimate* human = nullptr;
  bool has_depth_point = false;
  Eigen::Vector3d depth_point_base_m = Eigen::Vector3d::Zero();
  const JointPositions* decision_velocity_base_mps = nullptr;
  bool lagged = false;
};

// The situation with one tracked person alone (no untracked people yet).
Situation assess_person(const SafetyConfig& config, const SceneInput& in, const PersonInput& p,
                        const LinkFrames& frames, const ArmCapsules& caps, int n) {
  Situation s;
  const RobotModel& model = *in.model;
  const bool tracked = p.human != nullptr && p.human->tracked;
  s.present = tracked || p.has_depth_point;
  s.human = tracked ? p.human : nullptr;
  double sigma = 0.0;
  Eigen::Vector3d v_robot = Eigen::Vector3d::Zero();
  if (tracked) {
    const HumanEstimate& h = *p.human;
    s.pair = closest_pair(caps, n, capsule_links(model.config().capsules), h.cylinders);
    s.separation_m = s.pair.distance_m;
    s.approach_speed_mps =
        approach_speed(s.pair, human_point_velocity(s.pair, h.velocity_base_mps));
    s.human_speed_mps = max_joint_speed(h.velocity_base_mps);
    s.decision_velocity_base_mps = p.decision_velocity_base_mps;
    const JointPositions& v_decide = p.decision_velocity_base_mps != nullptr
                                         ? *p.decision_velocity_base_mps
                                         : h.velocity_base_mps;
    s.decision_approach_speed_mps =
        blended_approach_speed(caps, n, h.cylinders, v_decide, config.speed_filter.blend_m);
    s.decision_human_speed_mps = body_speed(v_decide);
    sigma = bone_sigma_m(h.joint_cov_base_m2, s.pair.bone);
    Jacobian6 j;
    point_jacobian(frames, s.pair.link, s.pair.p_robot_base_m, j);
    v_robot = j.topRows<3>() * in.qd_radps;
    s.robot_avoid_speed_mps = v_robot.dot(s.pair.n_base);  // n_base points human -> robot
    s.robot_speed_towards_mps = std::max(0.0, -s.robot_avoid_speed_mps);
    const int ee = std::max(0, model.config().capsules.count - 1);
    s.path_clearance_m =
        path_clearance(in, h.cylinders, caps[static_cast<std::size_t>(ee)].radius_m);
    s.impedes_path = s.path_clearance_m < config.rules.impede_distance_m;
    s.obstacle.cylinders = &h.cylinders;
  }
  // v_h (ISO/TS 15066 5.5.4.2): the tracked person's estimate towards the arm + k sigma only
  // while the track is trusted; the ISO 13855 speed for the untracked, first frames, dropouts
  // and inconsistent updates. The depth point is the tracked person's, so it shares his v_h.
  const SeparationConfig sep =
      p.lagged ? second_track_config(config.separation) : config.separation;
  s.speed = human_speed(sep, tracked ? p.human : nullptr, caps, n);
  s.obstacle.v_h_mps = s.speed.v_h_mps;
  s.obstacle.z_d_m = position_uncertainty_m(sep, sigma);
  s.obstacle.lagged = p.lagged;
  if (p.has_depth_point) {
    s.depth = depth_point_distance(caps, n, p.depth_point_base_m);
    s.separation_m = std::min(s.separation_m, s.depth.distance_m);
    s.obstacle.has_depth_point = true;
    s.obstacle.depth_point_base_m = p.depth_point_base_m;
  }
  s.protective =
      protective_separation(sep, s.obstacle.v_h_mps, s.robot_speed_towards_mps,
                            stopping_time_s(sep.stop_decel_radps2, in.qd_radps), s.obstacle.z_d_m);
  return s;
}

}  // namespace

Situation assess(const SafetyConfig& config, const SceneInput& in) {
  const RobotModel& model = *in.model;
  LinkFrames frames;
  forward_kinematics(model, in.q_rad, frames);
  ArmCapsules caps;
  const int n = arm_capsules(model, frames, caps);
  const PersonInput first{in.human, in.has_depth_point, in.depth_point_base_m,
                          in.decision_velocity_base_mps, false};
  Situation s = assess_person(config, in, first, frames, caps, n);
  const PersonInput second_in{in.second, in.has_second_depth_point, in.second_depth_point_base_m,
                              in.second_decision_velocity_base_mps, true};
  if ((in.second != nullptr && in.second->tracked) || in.has_second_depth_point) {
    Situation b = assess_person(config, in, second_in, frames, caps, n);
    // The nearer one governs (a person absent is at no distance), as the nearest of everyone
    // governs S_p (below): the rule table compares the governing separation with that person's
    // S_p. The guard keeps each one's own S_p (obstacle.second).
    const auto distance = [](const Situation& x) {
      return x.present ? x.separation_m : std::numeric_limits<double>::infinity();
    };
    Situation* gov = &s;
    Situation* other = &b;
    if (distance(b) < distance(s)) std::swap(gov, other);
    Situation out = *gov;
    out.governing = gov == &b ? 1 : 0;
    out.present = s.present || b.present;
    out.other_human = other->human;
    out.other_decision_velocity_base_mps = other->decision_velocity_base_mps;
    out.other_separation_m = other->separation_m;
    TrackedBody& body = out.obstacle.second;
    body.cylinders = other->obstacle.cylinders;
    body.v_h_mps = other->obstacle.v_h_mps;
    body.z_d_m = other->obstacle.z_d_m;
    body.has_depth_point = other->obstacle.has_depth_point;
    body.depth_point_base_m = other->obstacle.depth_point_base_m;
    body.lagged = other->obstacle.lagged;
    out.separation_m = std::min(out.separation_m, other->separation_m);
    s = out;
  }
  s.present = s.present || !in.untracked.empty();
  const ProtectiveSeparation tracked_protective = s.protective;
  add_untracked(config.separation, in, caps, n, s);
  s.obstacle.present = s.present;
  s.time_to_contact_s = time_to_contact(
      s.separation_m, std::max(0.0, s.approach_speed_mps) + s.robot_speed_towards_mps);
  // S_p of the person who governs the separation (telemetry, the report; the guard judges each
  // person with his own).
  const bool untracked_governs = s.untracked.valid && s.untracked.distance_m <= s.separation_m;
  s.protective =
      untracked_governs
          ? protective_separation(config.separation, s.obstacle.untracked_v_h_mps,
                                  s.robot_speed_towards_mps,
                                  stopping_time_s(config.separation.stop_decel_radps2, in.qd_radps),
                                  s.obstacle.untracked[s.untracked_slot].z_d_m)
          : tracked_protective;
  return s;
}

}  // namespace aca
