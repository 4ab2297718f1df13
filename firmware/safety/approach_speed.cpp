#include "firmware/safety/approach_speed.hpp"

#include <cmath>
#include <limits>

namespace aca {
namespace {

std::size_t idx(int i) {
  return static_cast<std::size_t>(i);
}

// The closest point of one bone to any of the arm's capsules.
HumanRobotPair closest_to_bone(const ArmCapsules& capsules, int n, const BodyCylinder& bone,
                               int b) {
  HumanRobotPair best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const CapsulePair c = capsule_distance(capsules[idx(i)], bone);
    if (c.distance_m < best.distance_m) {
      best.valid = true;
      best.bone = b;
      best.bone_t = c.t;
      best.distance_m = c.distance_m;
      const Eigen::Vector3d d = c.p1_axis_base_m - c.p2_axis_base_m;
      best.n_base = d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
    }
  }
  return best;
}

}  // namespace

double blended_approach_speed(const ArmCapsules& capsules, int n, const BodyCylinders& body,
                              const JointPositions& v, double blend_m) {
  std::array<HumanRobotPair, kBoneCount> pairs;
  double d_min = std::numeric_limits<double>::infinity();
  for (int b = 0; b < kBoneCount; ++b) {
    pairs[idx(b)] = closest_to_bone(capsules, n, body[idx(b)], b);
    d_min = std::fmin(d_min, pairs[idx(b)].distance_m);
  }
  if (!std::isfinite(d_min)) return 0.0;
  double sum_w = 0.0, sum = 0.0;
  for (const HumanRobotPair& p : pairs) {
    // blend_m = 0: only the closest bone(s) count (exp(-inf) = 0, exp(0) = 1).
    const double gap = p.distance_m - d_min;
    const double w = blend_m > 0.0 ? std::exp(-gap / blend_m) : (gap <= 0.0 ? 1.0 : 0.0);
    if (w < 1e-9) continue;
    sum_w += w;
    sum += w * approach_speed(p, human_point_velocity(p, v));
  }
  return sum_w > 0.0 ? sum / sum_w : 0.0;
}

double body_speed(const JointPositions& v) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& vj : v) sum += vj;
  return (sum / kJointCount).norm();
}

const JointPositions& HumanSpeedFilter::update(const HumanEstimate* human, double now_s) {
  if (human == nullptr || !human->tracked) {
    has_ = false;
    for (auto& v : v_) v.setZero();
    return v_;
  }
  const double dt = now_s - last_s_;
  last_s_ = now_s;
  if (!has_ || !(dt >= 0.0)) {
    v_ = human->velocity_base_mps;
    has_ = true;
    return v_;
  }
  const double tau = config_.time_constant_s;
  const double a = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& raw = human->velocity_base_mps[idx(j)];
    // A non-finite estimate would poison the filter for good: take the raw figure instead (the
    // tracker's own divergence check deals with it).
    v_[idx(j)] = raw.allFinite() && v_[idx(j)].allFinite()
                     ? Eigen::Vector3d(v_[idx(j)] + a * (raw - v_[idx(j)]))
                     : raw;
  }
  return v_;
}

}  // namespace aca
