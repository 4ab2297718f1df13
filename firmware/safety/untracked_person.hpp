#pragma once
// A person the sensor sees but nobody tracks (the skeleton sensor's second skeleton, or a
// position-only player): no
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

// A position-only player (the Kinect SDK's players beyond its two skeletons: one centre
// position, no joints): a vertical cylinder of body size around the centre, kPositionOnly*
// below. Its surface point nearest the arm (base frame) and that point's distance; false when
// the position is not finite or there is no capsule.
inline constexpr double kPositionOnlyRadiusM = 0.3;  // half a broad person's shoulders + arms
inline constexpr double kPositionOnlyBelowM = 1.0;   // centre (hips) to the soles, tall adult
inline constexpr double kPositionOnlyAboveM = 0.9;   // centre to the crown
bool position_only_nearest_point(const Eigen::Vector3d& centre_kinect_m,
                                 const Eigen::Isometry3d& base_from_kinect,
                                 const ArmCapsules& capsules, int capsule_count,
                                 Eigen::Vector3d& p_base_m, double& distance_m);

}  // namespace aca
