// The cell's true arm (platform/sim/truth_arm.hpp) lies inside the controller's capsules over
// the joint range, so the controller's separation never exceeds the true one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "platform/sim/truth_arm.hpp"

namespace aca::sim {
namespace {

constexpr double kStepM = 0.002;  // axis sampling; every axis point is within kStepM / 2 of one

// The deepest shortfall, over every true envelope, of containment in the controller's capsules
// at q: <= 0 means each true part's sphere at each sample (grown by kStepM / 2, which covers the
// axis between samples) lies inside some controller capsule.
double worst_containment_m(const RobotModel& controller, const RobotModel& truth,
                           const JointVector& q) {
  ArmCapsules caps, parts;
  const int n = arm_capsules(controller, q, caps);
  const int m = arm_capsules(truth, q, parts);
  double worst = -1.0;
  for (int i = 0; i < m; ++i) {
    const Capsule& p = parts[static_cast<std::size_t>(i)];
    const double length = (p.b_base_m - p.a_base_m).norm();
    const int samples = 1 + static_cast<int>(std::ceil(length / kStepM));
    for (int k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      const Eigen::Vector3d x = p.a_base_m + t * (p.b_base_m - p.a_base_m);
      // Surface distance of the point to the nearest capsule: -(depth inside it).
      const double inside = depth_point_distance(caps, n, x).distance_m;
      worst = std::max(worst, inside + p.radius_m + 0.5 * kStepM);
    }
  }
  return worst;
}

JointVector random_q(std::mt19937& rng, const JointLimits& lim) {
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j) {
    q(j) = std::uniform_real_distribution<double>(lim.q_min_rad(j), lim.q_max_rad(j))(rng);
  }
  return q;
}

TEST(TruthArm, TheControllersCapsulesContainTheTrueLinksOverTheJointRange) {
  const RobotConfig config;
  const RobotModel controller(config);
  const RobotModel truth(truth_arm_config(config));
  std::mt19937 rng(14);
  double worst = -1.0;
  for (int s = 0; s < 3000; ++s) {
    const JointVector q = random_q(rng, config.limits);
    worst = std::max(worst, worst_containment_m(controller, truth, q));
  }
  // The limits themselves (the corners of the range).
  for (int corner = 0; corner < (1 << kArmJoints); ++corner) {
    JointVector q;
    for (int j = 0; j < kArmJoints; ++j)
      q(j) = (corner >> j) & 1 ? config.limits.q_max_rad(j) : config.limits.q_min_rad(j);
    worst = std::max(worst, worst_containment_m(controller, truth, q));
  }
  EXPECT_LE(worst, 0.0) << "a true link sticks out of the controller's capsules by " << worst;
  std::printf("tightest containment over the joint range: %.4f m to spare\n", -worst);
}

// The check can fail: a true forearm 2 cm fatter than the controller's sticks out.
TEST(TruthArm, AFatterTrueLinkIsCaught) {
  RobotConfig config;
  RobotConfig fat = truth_arm_config(config);
  fat.capsules.capsules[6].radius_m = config.capsules.capsules[4].radius_m + 0.02;
  const RobotModel controller(config);
  const RobotModel truth(fat);
  EXPECT_GT(worst_containment_m(controller, truth, JointVector::Zero()), 0.01);
}

// The true envelopes are the cell's own, not a copy of the controller's.
TEST(TruthArm, DiffersFromTheControllersCapsules) {
  const RobotConfig config;
  const CapsuleSet truth = true_link_envelopes();
  double gap = 0.0;
  for (int i = 0; i < std::min(truth.count, config.capsules.count); ++i)
    gap = std::max(gap, std::abs(truth.capsules[static_cast<std::size_t>(i)].radius_m -
                                 config.capsules.capsules[static_cast<std::size_t>(i)].radius_m));
  EXPECT_GT(gap, 0.005);
}

}  // namespace
}  // namespace aca::sim
