#pragma once
// The APF's active obstacles as capsules with end-point velocities: the body cylinders (case 3,
// RETURN, the STOP probe) or one bounding sphere (case 2). Internal to firmware/planning.
#include <array>

#include "firmware/planning/plan.hpp"

namespace aca::planning {

// Room for both tracked people's bodies (or one's sphere and the other's body).
inline constexpr int kMaxObstacles = kMaxTrackedPeople * kBoneCount;

struct Obstacles {
  int count = 0;
  std::array<BodyCylinder, kMaxObstacles> shape{};
  std::array<Eigen::Vector3d, kMaxObstacles> v_a_base_mps{}, v_b_base_mps{};
};

Obstacles body_obstacles(const HumanEstimate& human);
// Appends the body's cylinders (room permitting: kMaxObstacles holds two bodies).
void add_body(const HumanEstimate& human, Obstacles& obstacles);
Obstacles sphere_obstacle(const BoundingSphere& sphere);

// Closest obstacle point to one arm capsule: surface distance, escape normal (obstacle ->
// robot), the robot's surface point, and the obstacle point's velocity.
struct Contact {
  bool valid = false;
  double distance_m = 1e9;
  Eigen::Vector3d n_base = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d p_robot_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_obstacle_base_mps = Eigen::Vector3d::Zero();
};
Contact closest_contact(const Capsule& capsule, const Obstacles& obstacles);
// The same for obstacle k alone.
Contact contact(const Capsule& capsule, const Obstacles& obstacles, int k);

}  // namespace aca::planning
