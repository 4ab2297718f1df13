#include "firmware/safety/untracked_person.hpp"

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

}  // namespace aca
