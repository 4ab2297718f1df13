#pragma once
// Human-robot geometry in the robot base frame: the closest pair between the arm's link capsules
// and the human's body cylinders, the human's approach speed along the line joining that pair
// (the paper's Fig. 7 component), time to contact, and a skeleton-free distance to the nearest
// raw depth point of the person.
//
// Body cylinders are treated as CAPSULES (the axis segment swept by a sphere of the cylinder's
// radius): a capsule contains the cylinder, so the distance is conservative by at most the
// radius at the flat end caps, and capsule-capsule distance is exact and cheap (one
// segment-segment closest-point query). Distances are surface-to-surface and negative when the
// shapes overlap.
#include <Eigen/Core>
#include <array>

#include "firmware/robot/capsules.hpp"
#include "firmware/tracking/body_model.hpp"

namespace aca {

using BodyCylinders = std::array<BodyCylinder, kBoneCount>;
using JointPositions = std::array<Eigen::Vector3d, kJointCount>;

// Surface distance between two capsules (segment distance minus both radii) and the points on
// both axes. p1 lies on the first capsule's axis, p2 on the second's.
struct CapsulePair {
  double distance_m = 0.0;
  double t = 0.0;  // parameter of p2 along the second axis (0 = a, 1 = b)
  Eigen::Vector3d p1_axis_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p2_axis_base_m = Eigen::Vector3d::Zero();
};
CapsulePair capsule_distance(const Capsule& robot, const BodyCylinder& body);

struct HumanRobotPair {
  bool valid = false;
  int capsule = -1;     // index into ArmCapsules
  int link = -1;        // link the capsule is fixed to (for point_jacobian)
  int bone = -1;        // body cylinder index: joins joint bone + 1 to its parent
  double bone_t = 0.0;  // 0 at the parent joint, 1 at the child joint
  // Surface points: on the capsule's surface / the cylinder's surface, along the joining line.
  Eigen::Vector3d p_robot_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_human_base_m = Eigen::Vector3d::Zero();
  // Unit vector from the human towards the robot (the direction the robot escapes along).
  Eigen::Vector3d n_base = Eigen::Vector3d::UnitX();
  double distance_m = 0.0;  // surface distance, < 0 when overlapping
};

// Closest pair over capsules [0, capsule_count) and all 14 cylinders. `capsule_links[i]` is the
// link capsule i is fixed to (model.config().capsules.capsules[i].link).
HumanRobotPair closest_pair(const ArmCapsules& capsules, int capsule_count,
                            const std::array<int, kMaxArmCapsules>& capsule_links,
                            const BodyCylinders& body);

// Closest cylinder to one capsule (the per-control-point query of the planners).
HumanRobotPair closest_to_capsule(const Capsule& capsule, const BodyCylinders& body);

// Velocity of the human's surface point of the pair: the two bone-end joint velocities
// interpolated linearly at bone_t.
Eigen::Vector3d human_point_velocity(const HumanRobotPair& pair,
                                     const JointPositions& joint_velocity_base_mps);

// Human approach speed along the joining line, positive when the human comes closer.
double approach_speed(const HumanRobotPair& pair, const Eigen::Vector3d& v_human_base_mps);

// Time until the surface distance reaches zero at the closing speed (human approach + robot
// speed towards the human); +infinity when not closing, 0 when already touching.
double time_to_contact(double distance_m, double closing_speed_mps);

// Skeleton-free distance: nearest raw depth point of the person (base frame) to the capsules.
struct DepthPointPair {
  bool valid = false;
  int capsule = -1;
  double distance_m = 0.0;  // surface distance of the capsule to the point
  Eigen::Vector3d p_robot_base_m = Eigen::Vector3d::Zero();
};
DepthPointPair depth_point_distance(const ArmCapsules& capsules, int capsule_count,
                                    const Eigen::Vector3d& p_point_base_m);

// Capsule -> link table from the robot model's capsule configuration.
std::array<int, kMaxArmCapsules> capsule_links(const CapsuleSet& set);

// The fastest joint's speed (|v|, m/s): the "static human" test.
double max_joint_speed(const JointPositions& joint_velocity_base_mps);

}  // namespace aca
