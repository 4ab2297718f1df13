#pragma once
// A tracked, upright person (arms hanging, facing -x: the robot) with the hip centre at hip_base_m
// and every joint moving at v_mps, with small joint and velocity covariances and the body
// cylinders: the shared test subject of the safety and planning tests.
#include <Eigen/Core>

#include "firmware/tracking/body_model.hpp"
#include "firmware/tracking/human_tracker.hpp"

namespace aca::test {

inline HumanEstimate standing_person(const Eigen::Vector3d& hip_base_m,
                                     const Eigen::Vector3d& v_mps) {
  HumanEstimate h;
  h.tracked = true;
  // Offsets from the hip centre (m), skeleton.hpp order.
  const Eigen::Vector3d offset[kJointCount] = {
      {0, 0, 0.80},     {0, 0, 0.55},     {0, -0.2, 0.52},  {0, -0.23, 0.24}, {0, -0.25, -0.02},
      {0, 0.2, 0.52},   {0, 0.23, 0.24},  {0, 0.25, -0.02}, {0, 0, 0.0},      {0, -0.1, -0.02},
      {0, -0.1, -0.45}, {0, -0.1, -0.88}, {0, 0.1, -0.02},  {0, 0.1, -0.45},  {0, 0.1, -0.88}};
  for (int i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    h.joint_base_m[k] = hip_base_m + offset[i];
    h.velocity_base_mps[k] = v_mps;
    h.joint_cov_base_m2[k] = 1e-4 * Eigen::Matrix3d::Identity();
    h.velocity_cov_base_m2ps2[k] = 1e-3 * Eigen::Matrix3d::Identity();
  }
  body_cylinders(h.joint_base_m, h.cylinders);
  return h;
}

}  // namespace aca::test
