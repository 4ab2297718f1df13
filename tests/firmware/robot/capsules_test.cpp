#include <gtest/gtest.h>

#include <random>

#include "firmware/robot/capsules.hpp"

namespace aca {
namespace {

TEST(Capsules, DefaultCapsulesAtZeroFollowTheLinks) {
  const RobotModel model{RobotConfig{}};
  ArmCapsules c;
  ASSERT_EQ(arm_capsules(model, JointVector::Zero(), c), 6);
  // Hand-computed from the frames at q = 0 (kinematics_test.cpp).
  const Eigen::Vector3d ends[6][2] = {
      {{0, 0, 0}, {0, 0, 0.25}},          {{0, 0, 0.25}, {0.15, 0, 0.25}},
      {{0.15, 0, 0.25}, {0.15, 0, 0.82}}, {{0.15, 0, 0.82}, {0.15, 0, 0.97}},
      {{0.15, 0, 0.97}, {0.80, 0, 0.97}}, {{0.80, 0, 0.97}, {0.80, 0, 0.72}},
  };
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE("capsule " + std::to_string(i));
    EXPECT_LT((c[static_cast<std::size_t>(i)].a_base_m - ends[i][0]).norm(), 1e-12);
    EXPECT_LT((c[static_cast<std::size_t>(i)].b_base_m - ends[i][1]).norm(), 1e-12);
    EXPECT_GE(c[static_cast<std::size_t>(i)].radius_m, 0.06);
    EXPECT_LE(c[static_cast<std::size_t>(i)].radius_m, 0.09);
  }
  EXPECT_EQ(c[6].radius_m, 0.0);
}

TEST(Capsules, TheChainStaysConnectedAtAnyPose) {
  const RobotModel model{RobotConfig{}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    JointVector q;
    for (int j = 0; j < kArmJoints; ++j) q(j) = u(rng);
    ArmCapsules c;
    const int n = arm_capsules(model, q, c);
    for (int i = 0; i + 1 < n - 1; ++i) {
      EXPECT_LT(
          (c[static_cast<std::size_t>(i)].b_base_m - c[static_cast<std::size_t>(i + 1)].a_base_m)
              .norm(),
          1e-12);
    }
    // The wrist capsule starts at the forearm's end (the wrist centre) and is 0.25 m long.
    EXPECT_LT((c[4].b_base_m - c[5].a_base_m).norm(), 1e-12);
    EXPECT_NEAR((c[5].b_base_m - c[5].a_base_m).norm(), 0.25, 1e-12);
    EXPECT_NEAR((c[2].b_base_m - c[2].a_base_m).norm(), 0.57, 1e-12);
  }
}

}  // namespace
}  // namespace aca
