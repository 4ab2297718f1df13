#pragma once
// Body cylinders (Du et al. 2018, Fig. 2): one cylinder per bone, its axis between the two tracked
// joints, its radius from anthropometric statistics scaled by the bone's length.
//
// Radii and nominal bone lengths: 50th-percentile adult values rounded from the NASA
// Anthropometric Source Book, Vol. II (NASA RP-1024, 1978) circumference and segment-length
// tables (radius = circumference / 2 pi): head 57 cm circumference, upper arm (biceps) 31 cm,
// forearm 27 cm, thigh 55 cm, calf 37 cm; trunk radius = half the chest breadth (~32 cm). The
// paper's "scaling relation" is read as: radius = nominal radius * (length / nominal length),
// clamped to [0.75, 1.33] so that a mis-tracked joint cannot inflate or shrink a limb absurdly.
#include <Eigen/Core>
#include <array>

#include "core/skeleton.hpp"

namespace aca {

struct BodyCylinder {
  Eigen::Vector3d a_base_m, b_base_m;  // axis end points (parent joint, child joint)
  double radius_m;
};

inline constexpr int kBoneCount = kJointCount - 1;  // bone i-1 joins joint i to its parent

struct BoneStatistics {
  double radius_m;
  double nominal_length_m;
};

// Indexed by the child joint (1..14): the bone parent(i) -> i.
inline constexpr std::array<BoneStatistics, kJointCount> kBoneStatistics = {{
    {0.0, 1.0},     // head: root, no bone
    {0.09, 0.25},   // head -> shoulder centre: head and neck (head circumference 57 cm)
    {0.06, 0.18},   // shoulder centre -> right shoulder (deltoid/shoulder)
    {0.05, 0.30},   // right upper arm (biceps circumference 31 cm)
    {0.043, 0.27},  // right forearm (27 cm)
    {0.06, 0.18},   // left shoulder
    {0.05, 0.30},   // left upper arm
    {0.043, 0.27},  // left forearm
    {0.16, 0.50},   // shoulder centre -> hip centre: trunk (chest breadth ~32 cm)
    {0.10, 0.10},   // hip centre -> right hip: pelvis
    {0.088, 0.43},  // right thigh (55 cm)
    {0.059, 0.43},  // right shank (calf 37 cm)
    {0.10, 0.10},   // left hip
    {0.088, 0.43},  // left thigh
    {0.059, 0.43},  // left shank
}};

// Radius of the bone ending at joint `child` for a measured length.
double bone_radius(int child, double length_m);

// Fills the 14 cylinders from joint positions in the base frame. The forearms' go on past the
// wrists by a hand (the skeleton has no hand joint).
void body_cylinders(const std::array<Eigen::Vector3d, kJointCount>& joint_base_m,
                    std::array<BodyCylinder, kBoneCount>& out);

}  // namespace aca
