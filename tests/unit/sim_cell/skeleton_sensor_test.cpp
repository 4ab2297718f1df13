#include <gtest/gtest.h>

#include <cmath>

#include "firmware/common/camera_pose.hpp"
#include "platform/sim/sim_skeleton_sensor.hpp"

namespace aca::sim {
namespace {

// A person standing 2 m in front of a camera that looks along base +x from 1.2 m height.
HumanTruth person_at(double x) {
  HumanTruth t;
  t.present = true;
  for (int j = 0; j < kJointCount; ++j) {
    t.joint_base_m[static_cast<std::size_t>(j)] = Eigen::Vector3d(x, 0.01 * j, 0.6 + 0.06 * j);
  }
  return t;
}

Eigen::Isometry3d camera() {
  CameraMount mount;
  mount.position_base_m = {0.0, 0.0, 1.2};
  mount.roll_rad = mount.pitch_rad = mount.yaw_rad = 0.0;
  return base_from_kinect(mount).inverse();
}

TEST(SimSkeletonSensor, DeliversAt30HzWithIncreasingSequence) {
  SimSkeletonSensor s;
  s.reset(1, 0, {}, camera());
  const HumanTruth p = person_at(2.0);
  int frames = 0;
  std::uint32_t last = 0;
  for (TimeNs t = 0; t < kNsPerS; t += 4 * kNsPerMs) {
    s.step_to(t, &p);
    SkeletonMeasurement m;
    if (s.latest(m) && m.sequence != last) {
      EXPECT_EQ(m.sequence, last + 1);
      last = m.sequence;
      ++frames;
    }
  }
  EXPECT_EQ(frames, 30);
}

TEST(SimSkeletonSensor, NoiseMatchesTheConfiguredJitterAndDepthModel) {
  SensorSpec spec;
  spec.joint_noise_m = 0.0;  // depth noise alone: sigma_z(2 m) = 1.2 + 1.9 * 1.6^2 = 6.06 mm
  SimSkeletonSensor s;
  s.reset(7, 0, spec, camera());
  const HumanTruth p = person_at(2.0);
  const Eigen::Vector3d truth_kinect = camera() * p.joint_base_m[0];
  double sum = 0, sum2 = 0, lateral = 0;
  int n = 0;
  for (TimeNs t = 0; n < 3000; t += SimSkeletonSensor::kFramePeriod) {
    s.step_to(t, &p);
    SkeletonMeasurement m;
    ASSERT_TRUE(s.latest(m));
    const Eigen::Vector3d e = m.joint_kinect_m[0] - truth_kinect;
    sum += e.z();
    sum2 += e.z() * e.z();
    lateral += std::abs(e.x()) + std::abs(e.y());
    ++n;
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  const double z = truth_kinect.z();
  EXPECT_NEAR(sd, 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4), 0.0005);
  EXPECT_NEAR(sum / n, 0.0, 0.0005);
  EXPECT_EQ(lateral, 0.0);
}

TEST(SimSkeletonSensor, SeesOnlyInsideTheFieldOfViewAndRange) {
  SimSkeletonSensor s;
  s.reset(1, 0, {}, camera());
  for (double x : {0.5, 4.5}) {  // nearer than 0.8 m, farther than 4 m
    HumanTruth p = person_at(x);
    s.step_to(static_cast<TimeNs>(x * 1e9), &p);
    SkeletonMeasurement m;
    ASSERT_TRUE(s.latest(m));
    EXPECT_FALSE(m.person_detected) << x;
  }
  HumanTruth side = person_at(2.0);
  for (auto& j : side.joint_base_m) j.y() = 2.0;  // 45 degrees off-axis: outside the 28.5 deg
  s.step_to(10 * kNsPerS, &side);
  SkeletonMeasurement m;
  ASSERT_TRUE(s.latest(m));
  EXPECT_FALSE(m.person_detected);
}

TEST(SimSkeletonSensor, SameSeedSameStream) {
  SimSkeletonSensor a, b;
  a.reset(42, 0, {}, camera());
  b.reset(42, 0, {}, camera());
  const HumanTruth p = person_at(2.0);
  a.step_to(0, &p);
  b.step_to(0, &p);
  SkeletonMeasurement ma, mb;
  a.latest(ma);
  b.latest(mb);
  EXPECT_EQ(ma.joint_kinect_m[3], mb.joint_kinect_m[3]);
}

TEST(SimSkeletonSensor, FaultsDropFreezeAndPoison) {
  SimSkeletonSensor s;
  s.reset(1, 0, {}, camera());
  const HumanTruth p = person_at(2.0);
  SkeletonMeasurement first, m;
  s.step_to(0, &p);
  s.latest(first);
  s.set_frozen(true);
  s.step_to(SimSkeletonSensor::kFramePeriod, &p);
  s.latest(m);
  EXPECT_EQ(m.sequence, first.sequence + 1);
  EXPECT_EQ(m.joint_kinect_m[5], first.joint_kinect_m[5]);
  s.set_frozen(false);
  s.set_dropout(true);
  s.step_to(2 * SimSkeletonSensor::kFramePeriod, &p);
  s.latest(m);
  EXPECT_EQ(m.sequence, first.sequence + 1);  // nothing new
  s.set_dropout(false);
  s.set_nan_joint(4);
  s.step_to(3 * SimSkeletonSensor::kFramePeriod, &p);
  s.latest(m);
  EXPECT_TRUE(std::isnan(m.joint_kinect_m[4].x()));
}

// A second person comes as the untracked skeleton (the SDK tracks two), near his true joints,
// and the first person's measurement is the same with or without him: one person's random
// stream does not depend on the other's.
TEST(SimSkeletonSensor, ReportsASecondPersonWithoutChangingTheFirst) {
  SimSkeletonSensor alone, both;
  alone.reset(5, 0, {}, camera());
  both.reset(5, 0, {}, camera());
  const HumanTruth p = person_at(2.0), q = person_at(3.0);
  alone.step_to(0, &p);
  both.step_to(0, &p, &q);
  SkeletonMeasurement a, b;
  ASSERT_TRUE(alone.latest(a));
  ASSERT_TRUE(both.latest(b));
  EXPECT_FALSE(a.other_detected);
  ASSERT_TRUE(b.other_detected);
  for (int j = 0; j < kJointCount; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    EXPECT_EQ(a.joint_kinect_m[jj], b.joint_kinect_m[jj]) << j;
    if (!b.other_visible[jj]) continue;
    EXPECT_LT((b.other_joint_kinect_m[jj] - camera() * q.joint_base_m[jj]).norm(), 0.1) << j;
  }
}

}  // namespace
}  // namespace aca::sim
