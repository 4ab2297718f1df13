#pragma once
// Distance from a point of the Kinect frame to the arm's surface: the arm's capsules moved into
// the Kinect frame once per frame, then min over capsules of (distance to the axis - radius).
// Float arithmetic: the inputs are depth readings with millimetre resolution.
#include <Eigen/Geometry>
#include <array>
#include <span>

#include "firmware/robot/capsule.hpp"

namespace aca::perception {

inline constexpr int kMaxArmCapsulesSeen = 16;

class ArmDistance {
 public:
  // capsules_base: the arm at the frame's capture time; base_from_kinect: the extrinsics.
  // Capsules beyond kMaxArmCapsulesSeen are ignored (count() says how many are used).
  void set(std::span<const Capsule> capsules_base, const Eigen::Isometry3d& base_from_kinect);
  int count() const { return count_; }
  // Signed distance of p_kinect to the nearest capsule surface (m; negative inside); a large
  // value when there are no capsules.
  float distance(const Eigen::Vector3f& p_kinect) const;
  // The same for a packet of points (by coordinate), lane by lane distance()'s bits.
  using Packet = Eigen::internal::packet_traits<float>::type;
  static constexpr int kLanes = Eigen::internal::packet_traits<float>::size;
  Packet distances(const Packet& x, const Packet& y, const Packet& z) const;

 private:
  std::array<Eigen::Vector3f, kMaxArmCapsulesSeen> a_kinect_;
  std::array<Eigen::Vector3f, kMaxArmCapsulesSeen> axis_kinect_;  // b - a
  std::array<float, kMaxArmCapsulesSeen> inv_length2_;            // 1 / |b - a|^2 (0: a point)
  std::array<float, kMaxArmCapsulesSeen> radius_;
  int count_;
};

}  // namespace aca::perception
