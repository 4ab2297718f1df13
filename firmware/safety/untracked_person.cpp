#include "firmware/safety/untracked_person.hpp"

#include <limits>

namespace aca {

bool untracked_body(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                    const std::array<bool, kJointCount>& visible,
                    const Eigen::Isometry3d& base_from_kinect, BodyCylinders& out) {
  int seen = 0, first = -1;
  for (int j = 0; j < kJointCount; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!visible[jj]) continue;
    if (!joint_kinect_m[jj].allFinite()) return false;
    if (first < 0) first = j;
    ++seen;
  }
  if (seen < 2) return false;
  std::array<Eigen::Vector3d, kJointCount> joint_base_m;
  // Parents come before their children in the joint order, so one pass resolves every joint.
  for (int j = 0; j < kJointCount; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const int parent = kJointParent[jj];
    if (visible[jj]) {
      joint_base_m[jj] = base_from_kinect * joint_kinect_m[jj];
    } else if (parent >= 0) {
      joint_base_m[jj] = joint_base_m[static_cast<std::size_t>(parent)];
    } else {
      joint_base_m[jj] = base_from_kinect * joint_kinect_m[static_cast<std::size_t>(first)];
    }
  }
  body_cylinders(joint_base_m, out);
  return true;
}

bool untracked_nearest_point(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                             const std::array<bool, kJointCount>& visible,
                             const Eigen::Isometry3d& base_from_kinect, const ArmCapsules& capsules,
                             int capsule_count,
                             const std::array<int, kMaxArmCapsules>& capsule_links,
                             Eigen::Vector3d& p_base_m) {
  BodyCylinders body;
  if (!untracked_body(joint_kinect_m, visible, base_from_kinect, body)) return false;
  const HumanRobotPair pair = closest_pair(capsules, capsule_count, capsule_links, body);
  if (!pair.valid) return false;
  p_base_m = pair.p_human_base_m;
  return true;
}

// The body's axis runs vertically (base z is up) through the centre; the capsule's caps add the
// radius at both ends, so the axis stops short of the soles and the crown by it.
bool position_only_nearest_point(const Eigen::Vector3d& centre_kinect_m,
                                 const Eigen::Isometry3d& base_from_kinect,
                                 const ArmCapsules& capsules, int capsule_count,
                                 Eigen::Vector3d& p_base_m, double& distance_m) {
  if (!centre_kinect_m.allFinite() || capsule_count <= 0) return false;
  const Eigen::Vector3d c = base_from_kinect * centre_kinect_m;
  const double r = kPositionOnlyRadiusM;
  const BodyCylinder body{c - Eigen::Vector3d(0, 0, kPositionOnlyBelowM - r),
                          c + Eigen::Vector3d(0, 0, kPositionOnlyAboveM - r), r};
  distance_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < capsule_count; ++i) {
    const CapsulePair pair = capsule_distance(capsules[static_cast<std::size_t>(i)], body);
    if (pair.distance_m >= distance_m) continue;
    distance_m = pair.distance_m;
    const Eigen::Vector3d to_arm = pair.p1_axis_base_m - pair.p2_axis_base_m;
    const double len = to_arm.norm();
    // On the axis (the arm inside him): his axis point is as near as anything of him.
    p_base_m =
        len > 1e-12 ? Eigen::Vector3d(pair.p2_axis_base_m + r * to_arm / len) : pair.p2_axis_base_m;
  }
  return true;
}

}  // namespace aca
