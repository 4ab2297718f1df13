#pragma once
// The paper's skeleton model for the UKF (Du et al. 2018, eq. 15-21), on any joint tree.
//
// State (eq. 16), 6 values per joint, joint i at rows 6i..6i+5:
//   root (the paper's joint 1, the head): P1 (Kinect frame, m), v1 (m/s)
//   joint i > 0:                          P_i (m), theta_i (rad/s)
// theta_i is the angular RATE of the bone parent(i) -> i, as roll/pitch/yaw about the Kinect axes
// X0 Y0 Z0: over a step of dt the bone turns by R(dt * theta_i) of eq. 17-19 (docs/tracking.md
// explains this reading of the paper and how dt enters).
// Process (eq. 20, 15):  P1' = P1 + dt v1,  v1' = v1,
//                        P_i' = P_parent' + R(dt theta_i) (P_i - P_parent),  theta_i' = theta_i.
// Measurement (eq. 21):  the joint positions, z[3i + c] = x[6i + c].
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/skeleton.hpp"
#include "firmware/tracking/euler_rotation.hpp"

namespace aca::tracking {

// A joint tree: kParent (parents before children) and kLimb, the fast, badly measured ends of the
// limbs (elbows, wrists, knees, feet), whose noise is configured apart (TrackingConfig).
inline constexpr std::array<bool, kJointCount> kSkeletonLimb = {false, false, false, true,  true,
                                                                false, true,  true,  false, false,
                                                                true,  true,  false, true,  true};

// The 15-joint tree of the paper's Fig. 2 (core/skeleton.hpp), rooted at the head.
struct Skeleton15Tree {
  static constexpr int kJoints = kJointCount;
  static constexpr std::array<std::int8_t, kJointCount> kParent = kJointParent;
  static constexpr std::array<bool, kJointCount> kLimb = kSkeletonLimb;
};

// The same bones rooted at the hip centre (the tracker's order; docs/tracking.md, "Root"): the
// pelvis moves most smoothly, and a nodding head no longer drags the whole body's velocity.
// kSkeletonJoint[k] is the skeleton.hpp index of tracker joint k.
struct HipRootedTree {
  static constexpr int kJoints = kJointCount;
  static constexpr std::array<std::int8_t, kJointCount> kSkeletonJoint = {
      8, 1, 0, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14};
  static constexpr std::array<std::int8_t, kJointCount> kParent = {-1, 0, 1, 1,  3, 4,  1, 6,
                                                                   7,  0, 9, 10, 0, 12, 13};
  static constexpr std::array<bool, kJointCount> kLimb = {false, false, false, false, true,
                                                          true,  false, true,  true,  false,
                                                          true,  true,  false, true,  true};
};

template <typename Tree>
class SkeletonModel {
 public:
  static constexpr int kJoints = Tree::kJoints;
  static constexpr int kStateSize = 6 * kJoints;
  static constexpr int kMeasSize = 3 * kJoints;
  static constexpr int kNonlinearRows = 3 * (kJoints - 1);
  // Joint i's rows of f depend only on joint i and its ancestors, all listed before it.
  static constexpr int kDependencyBlock = 6;
  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Meas = Eigen::Matrix<double, kMeasSize, 1>;

  static constexpr int pos_row(int joint) { return 6 * joint; }
  static constexpr int rate_row(int joint) { return 6 * joint + 3; }  // v1 for the root

  static constexpr bool parents_precede_children() {
    if (Tree::kParent[0] != -1) return false;
    for (int i = 1; i < kJoints; ++i) {
      if (Tree::kParent[static_cast<std::size_t>(i)] < 0 ||
          Tree::kParent[static_cast<std::size_t>(i)] >= i)
        return false;
    }
    return true;
  }
  static_assert(parents_precede_children(),
                "joint tree must list every parent before its children");

  static constexpr std::array<int, kNonlinearRows> make_nonlinear_rows() {
    std::array<int, kNonlinearRows> rows{};
    for (int i = 1; i < kJoints; ++i)
      for (int c = 0; c < 3; ++c) rows[static_cast<std::size_t>(3 * (i - 1) + c)] = pos_row(i) + c;
    return rows;
  }
  static constexpr std::array<int, kMeasSize> make_measured_rows() {
    std::array<int, kMeasSize> rows{};
    for (int i = 0; i < kJoints; ++i)
      for (int c = 0; c < 3; ++c) rows[static_cast<std::size_t>(3 * i + c)] = pos_row(i) + c;
    return rows;
  }
  static constexpr std::array<int, kNonlinearRows> kNonlinearRow = make_nonlinear_rows();
  static constexpr std::array<int, kMeasSize> kMeasuredRow = make_measured_rows();

  static constexpr int parent(int joint) { return Tree::kParent[static_cast<std::size_t>(joint)]; }
  static constexpr bool is_limb(int joint) { return Tree::kLimb[static_cast<std::size_t>(joint)]; }

  void set_dt(double dt) { dt_ = dt; }
  double dt() const { return dt_; }

  // Plain eq. 15/20 over dt: the reference form (prediction outputs, tests).
  static void propagate(const State& x, double dt, State& y) {
    y.template segment<3>(0) = x.template segment<3>(0) + dt * x.template segment<3>(3);
    y.template segment<3>(3) = x.template segment<3>(3);
    for (int i = 1; i < kJoints; ++i) {
      const int p = parent(i);
      const Eigen::Matrix3d r = rotation_from_euler(dt * x.template segment<3>(rate_row(i)));
      y.template segment<3>(pos_row(i)) =
          y.template segment<3>(pos_row(p)) +
          r * (x.template segment<3>(pos_row(i)) - x.template segment<3>(pos_row(p)));
      y.template segment<3>(rate_row(i)) = x.template segment<3>(rate_row(i));
    }
  }

  // y0 = f(x); caches the half-angle sines/cosines of every joint's mean rotation.
  void propagate_mean(const State& x, State& y0) {
    for (int i = 1; i < kJoints; ++i)
      mean_half_[i] = half_angles(dt_ * x.template segment<3>(rate_row(i)));
    propagate(x, dt_, y0);
  }

  // f(x + delta) and f(x - delta) where delta is zero above first_row. Joints whose rows all lie
  // above first_row (and so all their ancestors) are unchanged: copied from y0. The rotations of
  // the pair share sin/cos of dt*delta/2 through the angle-sum formulas, so a pair costs three
  // (mostly small-angle) sincos per changed joint instead of twelve.
  void propagate_pair(const State& x, const State& delta, int first_row, const State& y0,
                      State& y_plus, State& y_minus) const {
    const int first_joint = first_row / 6;
    const int rows_before = 6 * first_joint;
    y_plus.head(rows_before) = y0.head(rows_before);
    y_minus.head(rows_before) = y0.head(rows_before);
    int start = first_joint;
    if (first_joint == 0) {
      const auto p = x.template segment<3>(0);
      const auto v = x.template segment<3>(3);
      const auto dp = delta.template segment<3>(0);
      const auto dv = delta.template segment<3>(3);
      y_plus.template segment<3>(0) = (p + dp) + dt_ * (v + dv);
      y_minus.template segment<3>(0) = (p - dp) + dt_ * (v - dv);
      y_plus.template segment<3>(3) = v + dv;
      y_minus.template segment<3>(3) = v - dv;
      start = 1;
    }
    for (int i = start; i < kJoints; ++i) {
      const int p = parent(i);
      const HalfAngles& a = mean_half_[i];
      HalfAngles hp, hm;
      for (int k = 0; k < 3; ++k) {
        const double b = 0.5 * dt_ * delta(rate_row(i) + k);
        double sb, cb;
        small_angle_sincos(b, sb, cb);
        hp.s[k] = a.s[k] * cb + a.c[k] * sb;
        hp.c[k] = a.c[k] * cb - a.s[k] * sb;
        hm.s[k] = a.s[k] * cb - a.c[k] * sb;
        hm.c[k] = a.c[k] * cb + a.s[k] * sb;
      }
      const Eigen::Vector3d pos = x.template segment<3>(pos_row(i));
      const Eigen::Vector3d ppos = x.template segment<3>(pos_row(p));
      const Eigen::Vector3d dpos = delta.template segment<3>(pos_row(i));
      const Eigen::Vector3d dppos = delta.template segment<3>(pos_row(p));
      const Eigen::Matrix3d rp = dcm_from_quaternion(quaternion_from_half_angles(hp));
      const Eigen::Matrix3d rm = dcm_from_quaternion(quaternion_from_half_angles(hm));
      y_plus.template segment<3>(pos_row(i)) =
          y_plus.template segment<3>(pos_row(p)) + rp * ((pos + dpos) - (ppos + dppos));
      y_minus.template segment<3>(pos_row(i)) =
          y_minus.template segment<3>(pos_row(p)) + rm * ((pos - dpos) - (ppos - dppos));
      const auto th = x.template segment<3>(rate_row(i));
      const auto dth = delta.template segment<3>(rate_row(i));
      y_plus.template segment<3>(rate_row(i)) = th + dth;
      y_minus.template segment<3>(rate_row(i)) = th - dth;
    }
  }

  static void measure(const State& x, Meas& z) {
    for (int i = 0; i < kJoints; ++i)
      z.template segment<3>(3 * i) = x.template segment<3>(pos_row(i));
  }

 private:
  double dt_ = 0.0;
  std::array<HalfAngles, kJoints> mean_half_{};
};

}  // namespace aca::tracking
