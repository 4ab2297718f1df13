#pragma once
// A person the sensor sees but nobody tracks (the skeleton sensor's second skeleton): no
// velocity, no history, one noisy frame of joints. Safety keeps the arm away from the nearest
// point of its body, grown at the worst-case human speed (separation_guard.hpp).
#include <Eigen/Geometry>
#include <array>

#include "firmware/safety/human_robot_geometry.hpp"

namespace aca {

// The body cylinders of one frame of joints (Kinect frame) in the base frame. A hidden joint is
// put on its parent (a hidden limb adds nothing that can be known), a hidden head on the first
// visible joint. False, out untouched, when fewer than two joints are visible or any used
// coordinate is not finite.
bool untracked_body(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                    const std::array<bool, kJointCount>& visible,
                    const Eigen::Isometry3d& base_from_kinect, BodyCylinders& out);

// The point of that body nearest the arm's capsules (base frame); false when there is no body.
bool untracked_nearest_point(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                             const std::array<bool, kJointCount>& visible,
                             const Eigen::Isometry3d& base_from_kinect, const ArmCapsules& capsules,
                             int capsule_count,
                             const std::array<int, kMaxArmCapsules>& capsule_links,
                             Eigen::Vector3d& p_base_m);

}  // namespace aca
