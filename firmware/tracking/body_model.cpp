#include "firmware/tracking/body_model.hpp"

#include <algorithm>

namespace aca {

double bone_radius(int child, double length_m) {
  const BoneStatistics& s = kBoneStatistics[static_cast<std::size_t>(child)];
  const double scale = std::clamp(length_m / s.nominal_length_m, 0.75, 1.33);
  return s.radius_m * scale;
}

void body_cylinders(const std::array<Eigen::Vector3d, kJointCount>& joint_base_m,
                    std::array<BodyCylinder, kBoneCount>& out) {
  for (int i = 1; i < kJointCount; ++i) {
    const auto& a =
        joint_base_m[static_cast<std::size_t>(kJointParent[static_cast<std::size_t>(i)])];
    const auto& b = joint_base_m[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i - 1)] = BodyCylinder{a, b, bone_radius(i, (b - a).norm())};
  }
}

}  // namespace aca
