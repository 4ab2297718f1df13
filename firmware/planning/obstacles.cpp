#include "firmware/planning/obstacles.hpp"

#include "firmware/safety/human_robot_geometry.hpp"

namespace aca::planning {

Obstacles body_obstacles(const HumanEstimate& h) {
  Obstacles o;
  add_body(h, o);
  return o;
}

void add_body(const HumanEstimate& h, Obstacles& o) {
  if (o.count + kBoneCount > kMaxObstacles) return;
  for (int b = 0; b < kBoneCount; ++b) {
    const auto child = static_cast<std::size_t>(b + 1);
    const auto k = static_cast<std::size_t>(o.count + b);
    o.shape[k] = h.cylinders[static_cast<std::size_t>(b)];
    o.v_a_base_mps[k] = h.velocity_base_mps[static_cast<std::size_t>(kJointParent[child])];
    o.v_b_base_mps[k] = h.velocity_base_mps[child];
  }
  o.count += kBoneCount;
}

Obstacles sphere_obstacle(const BoundingSphere& s) {
  Obstacles o;
  o.count = 1;
  o.shape[0] = BodyCylinder{s.centre_base_m, s.centre_base_m, s.radius_m};
  o.v_a_base_mps[0] = o.v_b_base_mps[0] = s.velocity_base_mps;
  return o;
}

Contact contact(const Capsule& capsule, const Obstacles& o, int i) {
  const auto k = static_cast<std::size_t>(i);
  const CapsulePair c = capsule_distance(capsule, o.shape[k]);
  Contact ct;
  ct.valid = true;
  ct.distance_m = c.distance_m;
  const Eigen::Vector3d d = c.p1_axis_base_m - c.p2_axis_base_m;
  ct.n_base = d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
  ct.p_robot_base_m = c.p1_axis_base_m - capsule.radius_m * ct.n_base;
  ct.v_obstacle_base_mps = (1.0 - c.t) * o.v_a_base_mps[k] + c.t * o.v_b_base_mps[k];
  return ct;
}

Contact closest_contact(const Capsule& capsule, const Obstacles& o) {
  Contact best;
  for (int i = 0; i < o.count; ++i) {
    const Contact c = contact(capsule, o, i);
    if (c.distance_m < best.distance_m) best = c;
  }
  return best;
}

}  // namespace aca::planning
