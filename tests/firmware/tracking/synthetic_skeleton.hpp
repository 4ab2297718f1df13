#pragma once
// A synthetic walker for tracking tests: a 15-joint body in the Kinect frame (y down, z forward),
// walking across the view at 2.5 m depth with swinging arms and legs.
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/skeleton.hpp"

namespace aca::test {

inline std::array<Eigen::Vector3d, kJointCount> walker_pose(double t, double speed_mps = 0.8) {
  std::array<Eigen::Vector3d, kJointCount> p;
  const double swing = 0.5 * std::sin(2.0 * M_PI * 0.9 * t);  // rad
  const Eigen::Vector3d head(-1.0 + speed_mps * t, -0.6, 2.5);
  p[0] = head;
  p[1] = head + Eigen::Vector3d(0, 0.25, 0);
  p[2] = p[1] + Eigen::Vector3d(0.18, 0.02, 0);
  p[5] = p[1] + Eigen::Vector3d(-0.18, 0.02, 0);
  p[8] = p[1] + Eigen::Vector3d(0, 0.5, 0);
  p[9] = p[8] + Eigen::Vector3d(0.1, 0, 0);
  p[12] = p[8] + Eigen::Vector3d(-0.1, 0, 0);
  auto limb = [](const Eigen::Vector3d& base, double angle, double len) {
    Eigen::Vector3d out = base;
    out.x() += len * std::sin(angle);
    out.y() += len * std::cos(angle);
    return out;
  };
  p[3] = limb(p[2], swing, 0.3);
  p[4] = limb(p[3], 1.3 * swing, 0.27);
  p[6] = limb(p[5], -swing, 0.3);
  p[7] = limb(p[6], -1.3 * swing, 0.27);
  p[10] = limb(p[9], -swing, 0.43);
  p[11] = limb(p[10], -swing + 0.3 * std::max(0.0, std::sin(2 * M_PI * 0.9 * t)), 0.43);
  p[13] = limb(p[12], swing, 0.43);
  p[14] = limb(p[13], swing + 0.3 * std::max(0.0, -std::sin(2 * M_PI * 0.9 * t)), 0.43);
  return p;
}

}  // namespace aca::test
