#include <algorithm>

#include "firmware/planning/plan.hpp"

namespace aca {

BoundingSphere human_bounding_sphere(const HumanEstimate& h, int bone, const SphereReach& reach,
                                     const JointPositions* velocity_base_mps) {
  const auto child = static_cast<std::size_t>(bone + 1);
  const auto parent = static_cast<std::size_t>(kJointParent[child]);
  const BodyCylinder& c = h.cylinders[static_cast<std::size_t>(bone)];
  const JointPositions& v = velocity_base_mps != nullptr ? *velocity_base_mps : h.velocity_base_mps;
  BoundingSphere s;
  s.centre_base_m = 0.5 * (c.a_base_m + c.b_base_m);
  s.velocity_base_mps = 0.5 * (v[parent] + v[child]);
  const double v_b = std::clamp(std::max(v[parent].norm(), v[child].norm()), reach.min_speed_mps,
                                std::max(reach.min_speed_mps, reach.max_speed_mps));
  s.radius_m = 0.5 * (c.b_base_m - c.a_base_m).norm() + c.radius_m + v_b * reach.horizon_s;
  return s;
}

bool on_path(const RobotModel& model, const JointVector& q, const Eigen::Vector3d& path_point,
             double tolerance_m) {
  return (flange_pose(model, q).translation() - path_point).norm() <= tolerance_m;
}

}  // namespace aca
