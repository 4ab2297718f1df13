#include "firmware/safety/human_robot_geometry.hpp"

#include <cmath>
#include <limits>

#include "firmware/safety/segment_distance.hpp"

namespace aca {
namespace {

std::size_t idx(int i) {
  return static_cast<std::size_t>(i);
}

// Direction from the human's axis point to the robot's; any fixed unit vector when the axes
// touch (the distance is then -r1 - r2 and the direction is arbitrary anyway).
Eigen::Vector3d escape_direction(const Eigen::Vector3d& p_robot, const Eigen::Vector3d& p_human) {
  const Eigen::Vector3d d = p_robot - p_human;
  const double n = d.norm();
  return n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::UnitZ();
}

HumanRobotPair make_pair(const Capsule& capsule, const BodyCylinder& body, const CapsulePair& c,
                         int bone) {
  HumanRobotPair p;
  p.valid = true;
  p.bone = bone;
  p.bone_t = c.t;
  p.distance_m = c.distance_m;
  p.n_base = escape_direction(c.p1_axis_base_m, c.p2_axis_base_m);
  p.p_robot_base_m = c.p1_axis_base_m - capsule.radius_m * p.n_base;
  p.p_human_base_m = c.p2_axis_base_m + body.radius_m * p.n_base;
  return p;
}

}  // namespace

CapsulePair capsule_distance(const Capsule& robot, const BodyCylinder& body) {
  const SegmentClosest s =
      closest_points(robot.a_base_m, robot.b_base_m, body.a_base_m, body.b_base_m);
  CapsulePair c;
  c.distance_m = s.distance_m - robot.radius_m - body.radius_m;
  c.t = s.t;
  c.p1_axis_base_m = s.p1_base_m;
  c.p2_axis_base_m = s.p2_base_m;
  return c;
}

HumanRobotPair closest_to_capsule(const Capsule& capsule, const BodyCylinders& body) {
  CapsulePair best;
  best.distance_m = std::numeric_limits<double>::infinity();
  int best_bone = -1;
  for (int b = 0; b < kBoneCount; ++b) {
    const CapsulePair c = capsule_distance(capsule, body[idx(b)]);
    if (c.distance_m < best.distance_m) {
      best = c;
      best_bone = b;
    }
  }
  if (best_bone < 0) return HumanRobotPair{};  // only with NaN input
  return make_pair(capsule, body[idx(best_bone)], best, best_bone);
}

HumanRobotPair closest_pair(const ArmCapsules& capsules, int capsule_count,
                            const std::array<int, kMaxArmCapsules>& links,
                            const BodyCylinders& body) {
  HumanRobotPair best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < capsule_count; ++i) {
    HumanRobotPair p = closest_to_capsule(capsules[idx(i)], body);
    if (p.valid && p.distance_m < best.distance_m) {
      p.capsule = i;
      p.link = links[idx(i)];
      best = p;
    }
  }
  return best;
}

Eigen::Vector3d human_point_velocity(const HumanRobotPair& pair, const JointPositions& v) {
  const int child = pair.bone + 1;
  const int parent = kJointParent[idx(child)];
  return (1.0 - pair.bone_t) * v[idx(parent)] + pair.bone_t * v[idx(child)];
}

double approach_speed(const HumanRobotPair& pair, const Eigen::Vector3d& v_human_base_mps) {
  // n points from the human to the robot: a human velocity along +n closes the gap.
  return v_human_base_mps.dot(pair.n_base);
}

double time_to_contact(double distance_m, double closing_speed_mps) {
  if (distance_m <= 0.0) return 0.0;
  if (closing_speed_mps <= 0.0) return std::numeric_limits<double>::infinity();
  return distance_m / closing_speed_mps;
}

DepthPointPair depth_point_distance(const ArmCapsules& capsules, int capsule_count,
                                    const Eigen::Vector3d& p) {
  DepthPointPair best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < capsule_count; ++i) {
    const Capsule& c = capsules[idx(i)];
    const double t = closest_parameter(c.a_base_m, c.b_base_m, p);
    const Eigen::Vector3d axis = c.a_base_m + t * (c.b_base_m - c.a_base_m);
    const double d = (p - axis).norm() - c.radius_m;
    if (d < best.distance_m) {
      best.valid = true;
      best.capsule = i;
      best.distance_m = d;
      best.p_robot_base_m = axis + c.radius_m * escape_direction(p, axis);
    }
  }
  return best;
}

std::array<int, kMaxArmCapsules> capsule_links(const CapsuleSet& set) {
  std::array<int, kMaxArmCapsules> links{};
  for (int i = 0; i < kMaxArmCapsules; ++i) links[idx(i)] = set.capsules[idx(i)].link;
  return links;
}

double max_joint_speed(const JointPositions& v) {
  double m = 0.0;
  for (const auto& vi : v) m = std::fmax(m, vi.norm());
  return m;
}

}  // namespace aca
