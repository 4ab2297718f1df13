// The rule table's speed signals (approach_speed.hpp): the soft minimum over bones is continuous
// where the closest bone switches, the low-pass passes a real step within its time constant and
// cuts one-frame spikes and frame-to-frame noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/safety/approach_speed.hpp"
#include "tests/support/standing_person.hpp"

namespace aca {
namespace {

using Eigen::Vector3d;

// One short horizontal capsule (a link of the arm) centred at p.
ArmCapsules link_at(const Vector3d& p) {
  ArmCapsules caps{};
  caps[0] = Capsule{p - Vector3d(0.05, 0, 0), p + Vector3d(0.05, 0, 0), 0.05};
  return caps;
}

double single_pair_figure(const ArmCapsules& caps, const HumanEstimate& h) {
  std::array<int, kMaxArmCapsules> links{};
  const HumanRobotPair p = closest_pair(caps, 1, links, h.cylinders);
  return approach_speed(p, human_point_velocity(p, h.velocity_base_mps));
}

constexpr double kDt = 0.004;

TEST(BlendedApproachSpeed, IsTheClosestPairsFigureWhenOneBoneIsFarCloser) {
  HumanEstimate h = test::standing_person({1.0, 0, 0.9}, {-0.3, 0, 0});
  const ArmCapsules caps = link_at({0.70, 0, 1.2});  // in front of the trunk, 0.14 m away
  const double single = single_pair_figure(caps, h);
  EXPECT_NEAR(single, 0.3, 1e-9);
  EXPECT_NEAR(blended_approach_speed(caps, 1, h.cylinders, h.velocity_base_mps, 0.0), single,
              1e-12);
  // The other bones are farther by more than the blend length: they hardly count.
  EXPECT_NEAR(blended_approach_speed(caps, 1, h.cylinders, h.velocity_base_mps, 0.05), single,
              0.02);
}

// The link sweeps sideways past the person at hand height: the closest bone switches from the
// right forearm to the pelvis to the left forearm. The right forearm swings towards the robot
// at 0.8 m/s, the rest of the body stands. The single closest pair jumps between the bones'
// figures from one cycle to the next; the soft minimum moves over within a few centimetres of
// the link's travel.
TEST(BlendedApproachSpeed, ClosestBoneSwitchMakesNoJump) {
  HumanEstimate h = test::standing_person({0.9, 0, 0.9}, Vector3d::Zero());
  h.velocity_base_mps[index(Joint::kRightElbow)] = {-0.4, 0, 0};
  h.velocity_base_mps[index(Joint::kRightWrist)] = {-0.8, 0, 0};
  double worst_single = 0.0, worst_blend = 0.0, lo = 1e9, hi = -1e9;
  double last_single = 0.0, last_blend = 0.0;
  const double v_link = 0.5;  // m/s sideways
  for (int k = 0; k <= 500; ++k) {
    const ArmCapsules caps = link_at({0.6, -0.5 + v_link * k * kDt, 0.85});
    const double single = single_pair_figure(caps, h);
    const double blend = blended_approach_speed(caps, 1, h.cylinders, h.velocity_base_mps, 0.05);
    if (k > 0) {
      worst_single = std::max(worst_single, std::abs(single - last_single));
      worst_blend = std::max(worst_blend, std::abs(blend - last_blend));
    }
    lo = std::min(lo, blend), hi = std::max(hi, blend);
    last_single = single, last_blend = blend;
  }
  EXPECT_GT(worst_single, 0.3);  // the raw figure does jump: the test sees a switch
  EXPECT_LT(worst_blend, 0.03);  // 2 mm of link travel per cycle: no jump
  EXPECT_GE(lo, -1e-9);          // and it stays within the bones' own figures
  EXPECT_LE(hi, 0.8 + 1e-9);
}

TEST(HumanSpeedFilter, StepInSpeedPassesWithinTheTimeConstant) {
  SpeedFilterConfig config;
  config.time_constant_s = 0.2;  // 50 cycles
  HumanSpeedFilter filter;
  filter.configure(config);
  const ArmCapsules caps = link_at({0.6, 0, 1.2});
  HumanEstimate h = test::standing_person({1.0, 0, 0.9}, Vector3d::Zero());
  const int k_step = 125, k_tau = 50;
  const double v_step = 0.8, v_danger = 0.2;
  double t_cross = -1.0, at_tau = 0.0, at_3tau = 0.0;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * kDt;
    const bool stepped = k >= k_step;
    for (auto& v : h.velocity_base_mps) v = stepped ? Vector3d(-v_step, 0, 0) : Vector3d::Zero();
    const double a = blended_approach_speed(caps, 1, h.cylinders, filter.update(&h, t), 0.05);
    if (!stepped) {
      EXPECT_NEAR(a, 0.0, 1e-12);
    }
    if (stepped && t_cross < 0 && a > v_danger) t_cross = (k - k_step) * kDt;
    if (k == k_step + k_tau) at_tau = a;
    if (k == k_step + 3 * k_tau) at_3tau = a;
  }
  EXPECT_GE(t_cross, 0.0);
  EXPECT_LT(t_cross, config.time_constant_s);  // case 1 is not delayed past tau
  // The unfiltered figure after the step (the other bones' lines are not all along x).
  const double steady = blended_approach_speed(caps, 1, h.cylinders, h.velocity_base_mps, 0.05);
  EXPECT_GT(steady, 0.9 * v_step);
  // k_tau cycles after the step the filter has taken k_tau + 1 samples of the new speed.
  const double tau = config.time_constant_s;
  EXPECT_NEAR(at_tau, steady * (1 - std::exp(-(k_tau + 1) * kDt / tau)), 1e-3);
  EXPECT_NEAR(at_3tau, steady * (1 - std::exp(-(3 * k_tau + 1) * kDt / tau)), 1e-3);
  EXPECT_GT(at_tau, 0.63 * steady);
}

// The UKF's velocity of a limb, held between 30 Hz frames: white noise of 0.5 m/s per axis, and
// one frame of a 5 m/s spike. The filtered figure's noise falls to about sqrt(T / 2 tau) of it.
TEST(HumanSpeedFilter, CutsFrameNoiseAndOneFrameSpikes) {
  SpeedFilterConfig config;
  config.time_constant_s = 0.15;
  HumanSpeedFilter filter;
  filter.configure(config);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> noise(0.0, 0.5);
  HumanEstimate h = test::standing_person({1.0, 0, 0.9}, Vector3d(-0.15, 0, 0));
  const ArmCapsules caps = link_at({0.6, 0, 1.2});
  double sum2 = 0.0, peak = 0.0;
  int n = 0;
  const double frame = 1.0 / 30.0;
  int last_frame = -1;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * kDt;
    const int f = static_cast<int>(t / frame);
    if (f != last_frame) {
      last_frame = f;
      for (auto& v : h.velocity_base_mps) {
        v = Vector3d(-0.15, 0, 0) + Vector3d(noise(rng), noise(rng), noise(rng));
        if (f == 400) v = Vector3d(-5.0, 0, 0);  // the spike
      }
    }
    const double a = blended_approach_speed(caps, 1, h.cylinders, filter.update(&h, t), 0.05);
    if (t > 1.0 && (f < 395 || f > 420)) sum2 += (a - 0.15) * (a - 0.15), ++n;
    if (f >= 400 && f <= 420) peak = std::max(peak, a);
  }
  const double sd = std::sqrt(sum2 / n);
  EXPECT_LT(sd, 0.5 * std::sqrt(frame / (2 * config.time_constant_s)) * 1.5);
  // One frame at 5 m/s: at most 5 (1 - exp(-frame / tau)) above the steady figure, plus noise.
  EXPECT_LT(peak, 0.15 + 5.0 * (1 - std::exp(-frame / config.time_constant_s)) + 0.3);
  EXPECT_LT(peak, 1.6);
}

TEST(HumanSpeedFilter, RestartsFromTheRawEstimateWhenThePersonIsReacquired) {
  HumanSpeedFilter filter;
  filter.configure(SpeedFilterConfig{});
  HumanEstimate h = test::standing_person({1.0, 0, 0.9}, Vector3d(-0.5, 0, 0));
  filter.update(&h, 0.0);
  EXPECT_TRUE(filter.valid());
  EXPECT_EQ(filter.velocity_base_mps()[0], Vector3d(-0.5, 0, 0));
  filter.update(nullptr, 0.004);
  EXPECT_FALSE(filter.valid());
  EXPECT_EQ(filter.velocity_base_mps()[0], Vector3d::Zero());
  h.velocity_base_mps.fill(Vector3d(0.3, 0, 0));
  filter.update(&h, 2.0);  // a new track: no memory of the old one
  EXPECT_EQ(filter.velocity_base_mps()[3], Vector3d(0.3, 0, 0));
  // A non-finite estimate is passed on as it is, not folded into the filter.
  h.velocity_base_mps[3] = Vector3d(NAN, 0, 0);
  filter.update(&h, 2.004);
  EXPECT_FALSE(filter.velocity_base_mps()[3].allFinite());
  h.velocity_base_mps[3] = Vector3d(0.3, 0, 0);
  filter.update(&h, 2.008);
  EXPECT_EQ(filter.velocity_base_mps()[3], Vector3d(0.3, 0, 0));
}

}  // namespace
}  // namespace aca

namespace aca {
namespace {

// "Static" is about the body: a standing person whose joints' estimates jitter independently
// (0.15 m/s each) reads far slower than the fastest joint; walking at 0.15 m/s reads 0.15.
TEST(BodySpeed, IsTheMeanJointVelocityNotTheFastestJoint) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.15 / std::sqrt(3.0));
  JointPositions v{};
  double worst_fastest = 0.0, worst_body = 0.0;
  for (int k = 0; k < 200; ++k) {
    for (auto& vj : v) vj = Vector3d(noise(rng), noise(rng), noise(rng));
    worst_fastest = std::max(worst_fastest, max_joint_speed(v));
    worst_body = std::max(worst_body, body_speed(v));
  }
  EXPECT_GT(worst_fastest, 0.2);  // the fastest joint would never read "static" (< 0.06)
  EXPECT_LT(worst_body, 0.12);
  v.fill(Vector3d(0.15, 0, 0));
  EXPECT_NEAR(body_speed(v), 0.15, 1e-12);
}

}  // namespace
}  // namespace aca
