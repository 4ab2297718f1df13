#include <gtest/gtest.h>

#include <array>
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

// The content tests want each skeleton at once; the latency has its own test below.
SensorSpec instant() {
  SensorSpec spec;
  spec.latency_ms = 0.0;
  spec.latency_jitter_ms = 0.0;
  return spec;
}

Eigen::Isometry3d camera() {
  CameraMount mount;
  mount.position_base_m = {0.0, 0.0, 1.2};
  mount.roll_rad = mount.pitch_rad = mount.yaw_rad = 0.0;
  return base_from_kinect(mount).inverse();
}

TEST(SimSkeletonSensor, DeliversAt30HzWithIncreasingSequence) {
  SimSkeletonSensor s;
  s.reset(1, 0, instant(), camera());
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
  SensorSpec spec = instant();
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
  s.reset(1, 0, instant(), camera());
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
  a.reset(42, 0, instant(), camera());
  b.reset(42, 0, instant(), camera());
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
  s.reset(1, 0, instant(), camera());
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
  alone.reset(5, 0, instant(), camera());
  both.reset(5, 0, instant(), camera());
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

// A third person comes as a position-only player (the SDK's players beyond its two skeletons):
// his hip centre with the joints' noise, in the same measurement (the same latency), and the two
// skeletons are the same with or without him (his noise is a stream drawn after theirs).
TEST(SimSkeletonSensor, ReportsAThirdPersonAsAPositionOnlyPlayer) {
  SimSkeletonSensor two, three;
  two.reset(5, 0, instant(), camera());
  three.reset(5, 0, instant(), camera());
  const HumanTruth p = person_at(2.0), q = person_at(3.0);
  HumanTruth r = person_at(2.5);
  for (auto& j : r.joint_base_m) j.y() += 0.5;
  const std::array<const HumanTruth*, 1> others = {&r};
  two.step_to(0, &p, &q);
  three.step_to(0, &p, &q, others);
  SkeletonMeasurement a, b;
  ASSERT_TRUE(two.latest(a));
  ASSERT_TRUE(three.latest(b));
  EXPECT_EQ(a.position_only_count, 0);
  ASSERT_EQ(b.position_only_count, 1);
  const auto hips = static_cast<std::size_t>(index(Joint::kHipCenter));
  EXPECT_LT((b.position_only_kinect_m[0] - camera() * r.joint_base_m[hips]).norm(), 0.1);
  EXPECT_TRUE(b.other_detected);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(a.joint_kinect_m[j], b.joint_kinect_m[j]) << j;
    EXPECT_EQ(a.other_joint_kinect_m[j], b.other_joint_kinect_m[j]) << j;
  }
  // Out of view: not reported (as the SDK, only who the camera sees).
  HumanTruth behind = r;
  for (auto& j : behind.joint_base_m) j.x() = -1.0;
  const std::array<const HumanTruth*, 1> unseen = {&behind};
  SimSkeletonSensor s;
  s.reset(5, 0, instant(), camera());
  s.step_to(0, &p, &q, unseen);
  ASSERT_TRUE(s.latest(b));
  EXPECT_EQ(b.position_only_count, 0);
}

// Each skeleton arrives its latency after its capture (the SDK skeleton's 146 ms by default),
// stamped with the capture time, in order, the jitter within 3 sigma of the mean; the noise of
// the joints is the same as without latency (its own random stream).
TEST(SimSkeletonSensor, DeliversEachSkeletonItsLatencyAfterTheCapture) {
  SimSkeletonSensor late, now;
  late.reset(3, 0, SensorSpec{}, camera());
  now.reset(3, 0, instant(), camera());
  const LatencySpec spec = sensor_latency(SensorSpec{}, false);
  EXPECT_EQ(spec.mean_ns, 146 * kNsPerMs);
  EXPECT_EQ(spec.jitter_ns, 8 * kNsPerMs);
  const HumanTruth p = person_at(2.0);
  std::uint32_t last = 0;
  std::array<Eigen::Vector3d, 200> instant_joint{};
  int delivered = 0;
  double sum_s = 0.0, sum2_s = 0.0;
  for (TimeNs t = 0; t < 5 * kNsPerS; t += kNsPerMs) {
    late.step_to(t, &p);
    now.step_to(t, &p);
    SkeletonMeasurement m;
    if (now.latest(m) && m.sequence < instant_joint.size()) {
      instant_joint[m.sequence] = m.joint_kinect_m[2];
    }
    if (!late.latest(m) || m.sequence == last) continue;
    // In order; two may arrive in the same step (a late one holds up the next), and then the
    // newest is what latest() shows.
    EXPECT_GT(m.sequence, last);
    last = m.sequence;
    const double age_s = to_seconds(t - m.time_ns);
    EXPECT_GE(age_s, to_seconds(spec.mean_ns - 3 * spec.jitter_ns) - 1e-3);
    EXPECT_LE(age_s, to_seconds(spec.max_ns()) + 1e-3);
    EXPECT_EQ(m.time_ns, static_cast<TimeNs>(m.sequence - 1) * SimSkeletonSensor::kFramePeriod);
    if (m.sequence < instant_joint.size()) {
      EXPECT_EQ(m.joint_kinect_m[2], instant_joint[m.sequence]);
    }
    sum_s += age_s;
    sum2_s += age_s * age_s;
    ++delivered;
  }
  ASSERT_GT(delivered, 140);
  const double mean_s = sum_s / delivered;
  EXPECT_NEAR(mean_s, 0.146, 0.002);
  EXPECT_NEAR(std::sqrt(sum2_s / delivered - mean_s * mean_s), 0.008, 0.002);
}

// A paced cell stepped late (the first step 2 s after the sensor's start: a slow boot on a loaded
// host) skips the frames it missed, as a sensor does: the next skeleton is captured within one
// frame period of the step, not 2 s in the past, so the loop never sees a stale stream that only
// catches up a frame a step (camera_stalled at the start).
TEST(SimSkeletonSensor, AStepLateSkipsTheMissedFrames) {
  SimSkeletonSensor s;
  s.reset(5, 0, instant(), camera());
  const HumanTruth p = person_at(2.0);
  s.step_to(0, &p);
  const TimeNs late = 2 * kNsPerS + 7 * kNsPerMs;
  s.step_to(late, &p);
  SkeletonMeasurement m;
  ASSERT_TRUE(s.latest(m));
  EXPECT_LE(late - m.time_ns, SimSkeletonSensor::kFramePeriod);
  EXPECT_EQ(m.time_ns % SimSkeletonSensor::kFramePeriod, 0);  // still on the 30 Hz grid
  EXPECT_EQ(m.sequence, 2u);  // the missed ones are not delivered later
  s.step_to(late + SimSkeletonSensor::kFramePeriod, &p);
  ASSERT_TRUE(s.latest(m));
  EXPECT_EQ(m.sequence, 3u);
}

}  // namespace
}  // namespace aca::sim
