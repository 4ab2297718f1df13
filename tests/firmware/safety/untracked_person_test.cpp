// The untracked person (the skeleton sensor's second skeleton): body from the visible joints,
// its nearest point to the arm.
#include "firmware/safety/untracked_person.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "firmware/robot/capsules.hpp"

namespace aca {
namespace {

using Eigen::Vector3d;
using Joints = std::array<Vector3d, kJointCount>;
using Visible = std::array<bool, kJointCount>;

// A standing person in the Kinect frame (x right, y down, z forward), 2 m in front of it.
Joints standing_kinect_m() {
  Joints j;
  const double z = 2.0;
  j[index(Joint::kHead)] = {0, -0.7, z};
  j[index(Joint::kShoulderCenter)] = {0, -0.45, z};
  j[index(Joint::kRightShoulder)] = {-0.18, -0.45, z};
  j[index(Joint::kRightElbow)] = {-0.2, -0.15, z};
  j[index(Joint::kRightWrist)] = {-0.2, 0.1, z};
  j[index(Joint::kLeftShoulder)] = {0.18, -0.45, z};
  j[index(Joint::kLeftElbow)] = {0.2, -0.15, z};
  j[index(Joint::kLeftWrist)] = {0.2, 0.1, z};
  j[index(Joint::kHipCenter)] = {0, 0.05, z};
  j[index(Joint::kRightHip)] = {-0.1, 0.05, z};
  j[index(Joint::kRightKnee)] = {-0.1, 0.48, z};
  j[index(Joint::kRightFoot)] = {-0.1, 0.9, z};
  j[index(Joint::kLeftHip)] = {0.1, 0.05, z};
  j[index(Joint::kLeftKnee)] = {0.1, 0.48, z};
  j[index(Joint::kLeftFoot)] = {0.1, 0.9, z};
  return j;
}

Eigen::Isometry3d some_mount() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Vector3d(1.0, -2.0, 1.5);
  return t;
}

Visible all_visible() {
  Visible v;
  v.fill(true);
  return v;
}

TEST(UntrackedPerson, AllVisibleGivesTheBodyCylindersInTheBaseFrame) {
  const Joints j = standing_kinect_m();
  BodyCylinders body;
  ASSERT_TRUE(untracked_body(j, all_visible(), some_mount(), body));
  Joints base;
  for (int i = 0; i < kJointCount; ++i) base[i] = some_mount() * j[i];
  BodyCylinders expected;
  body_cylinders(base, expected);
  for (int b = 0; b < kBoneCount; ++b) {
    EXPECT_TRUE(body[b].a_base_m.isApprox(expected[b].a_base_m)) << b;
    EXPECT_TRUE(body[b].b_base_m.isApprox(expected[b].b_base_m)) << b;
    EXPECT_DOUBLE_EQ(body[b].radius_m, expected[b].radius_m) << b;
  }
}

// A hidden joint's position is not used: the hidden wrist sits on the elbow, a hidden head on the
// first visible joint, whatever garbage the sensor left in them.
TEST(UntrackedPerson, HiddenJointsCollapseOntoWhatIsSeen) {
  Joints j = standing_kinect_m();
  Visible v = all_visible();
  j[index(Joint::kRightWrist)] = {50, 50, 50};
  v[index(Joint::kRightWrist)] = false;
  j[index(Joint::kHead)] = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  v[index(Joint::kHead)] = false;
  const Eigen::Isometry3d mount = some_mount();
  BodyCylinders body;
  ASSERT_TRUE(untracked_body(j, v, mount, body));
  const Vector3d elbow = mount * j[index(Joint::kRightElbow)];
  const Vector3d shoulder_centre = mount * j[index(Joint::kShoulderCenter)];
  const int forearm = index(Joint::kRightWrist) - 1, neck = index(Joint::kShoulderCenter) - 1;
  EXPECT_TRUE(body[forearm].a_base_m.isApprox(elbow));
  EXPECT_TRUE(body[forearm].b_base_m.isApprox(elbow));
  EXPECT_TRUE(body[neck].a_base_m.isApprox(shoulder_centre));
  for (const BodyCylinder& c : body) EXPECT_TRUE(c.a_base_m.allFinite() && c.b_base_m.allFinite());
}

TEST(UntrackedPerson, TooFewOrNonFiniteVisibleJointsGiveNoBody) {
  const Joints j = standing_kinect_m();
  Visible one{};
  one[index(Joint::kHipCenter)] = true;
  BodyCylinders body;
  EXPECT_FALSE(untracked_body(j, one, some_mount(), body));
  Joints bad = j;
  bad[index(Joint::kLeftKnee)].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(untracked_body(bad, all_visible(), some_mount(), body));
}

// The nearest point is on the body's surface, and no other body point is nearer the arm.
TEST(UntrackedPerson, NearestPointIsTheBodysPointNearestTheArm) {
  const RobotModel model{RobotConfig{}};
  ArmCapsules caps;
  const int n = arm_capsules(model, JointVector::Zero(), caps);
  const auto links = capsule_links(model.config().capsules);
  // The person 0.5 m in front of the flange, seen by a camera at the base looking along +x.
  Eigen::Isometry3d base_from_kinect = Eigen::Isometry3d::Identity();
  base_from_kinect.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // z forward = base x, y down = -z
  const Vector3d flange = flange_pose(model, JointVector::Zero()).translation();
  base_from_kinect.translation() = Vector3d(flange.x() - 1.5, flange.y(), flange.z() + 0.3);
  Vector3d p;
  ASSERT_TRUE(untracked_nearest_point(standing_kinect_m(), all_visible(), base_from_kinect, caps, n,
                                      links, p));
  const double d_point = depth_point_distance(caps, n, p).distance_m;
  BodyCylinders body;
  ASSERT_TRUE(untracked_body(standing_kinect_m(), all_visible(), base_from_kinect, body));
  const HumanRobotPair pair = closest_pair(caps, n, links, body);
  EXPECT_NEAR(d_point, pair.distance_m, 1e-9);
  EXPECT_GT(d_point, 0.0);
  Visible none{};
  EXPECT_FALSE(
      untracked_nearest_point(standing_kinect_m(), none, base_from_kinect, caps, n, links, p));
}

// A position-only player (one centre, no joints) is a body-sized vertical cylinder: its nearest
// point lies on the cylinder's surface, as far from the arm as the cylinder, and a person who
// stands farther off is farther.
TEST(UntrackedPerson, APositionOnlyPlayerIsABodySizedCylinder) {
  const RobotModel model{RobotConfig{}};
  ArmCapsules caps;
  const int n = arm_capsules(model, JointVector::Zero(), caps);
  Eigen::Isometry3d base_from_kinect = Eigen::Isometry3d::Identity();
  base_from_kinect.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // z forward = base x, y down = -z
  const Vector3d flange = flange_pose(model, JointVector::Zero()).translation();
  const Vector3d centre_base(flange.x() + 0.9, flange.y(), flange.z());
  const Vector3d centre_kinect = base_from_kinect.inverse() * centre_base;
  Vector3d p;
  double d = 0.0;
  ASSERT_TRUE(position_only_nearest_point(centre_kinect, base_from_kinect, caps, n, p, d));
  EXPECT_NEAR((p - centre_base).head<2>().norm(), kPositionOnlyRadiusM, 1e-9);
  EXPECT_NEAR(depth_point_distance(caps, n, p).distance_m, d, 1e-9);
  const BodyCylinder body{centre_base - Vector3d(0, 0, kPositionOnlyBelowM - kPositionOnlyRadiusM),
                          centre_base + Vector3d(0, 0, kPositionOnlyAboveM - kPositionOnlyRadiusM),
                          kPositionOnlyRadiusM};
  double nearest = 1e9;
  for (int i = 0; i < n; ++i)
    nearest = std::min(nearest, capsule_distance(caps[i], body).distance_m);
  EXPECT_NEAR(d, nearest, 1e-9);
  Vector3d p_far;
  double d_far = 0.0;
  const Vector3d farther = base_from_kinect.inverse() * (centre_base + Vector3d(0.5, 0, 0));
  ASSERT_TRUE(position_only_nearest_point(farther, base_from_kinect, caps, n, p_far, d_far));
  EXPECT_GT(d_far, d + 0.4);
  const Vector3d nan(std::numeric_limits<double>::quiet_NaN(), 0, 2);
  EXPECT_FALSE(position_only_nearest_point(nan, base_from_kinect, caps, n, p, d));
}

}  // namespace
}  // namespace aca
