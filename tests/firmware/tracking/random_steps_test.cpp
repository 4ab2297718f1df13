// 10^6 random steps with random masks, noise, NaNs, gaps and detections on a 3-joint chain: the
// same UKF / model / tracker templates as the 15-joint filter at n = 18 (so the run takes seconds).
// After every step the state must be finite and the covariance SPD.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "core/rt_state.hpp"
#include "firmware/tracking/joint_tracker.hpp"

namespace aca::tracking {
namespace {

struct Chain3Tree {
  static constexpr int kJoints = 3;
  static constexpr std::array<std::int8_t, 3> kParent = {-1, 0, 1};
  static constexpr std::array<bool, 3> kLimb = {false, false, true};
};
using Tracker = JointTracker<Chain3Tree>;
ACA_RT_STATE Tracker g_tracker;

// 10^6 steps in CI (10^5 under the sanitizers); make soak runs 10^7 (ACA_UKF_STEPS).
std::int64_t step_count() {
  if (const char* env = std::getenv("ACA_UKF_STEPS")) return std::strtoll(env, nullptr, 10);
#ifdef ACA_SANITIZE
  return 100'000;
#else
  return 1'000'000;
#endif
}

TEST(RandomSteps, MillionStepsStayFiniteAndSpd) {
  g_tracker.configure(TrackingConfig{});
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01;
  JointObservation<3> obs;
  TimeNs t = 0;
  const Eigen::Vector3d base(0.0, 0.0, 2.0);
  std::int64_t non_spd = 0, non_finite = 0;
  const std::int64_t kSteps = step_count();
  for (std::int64_t step = 0; step < kSteps; ++step) {
    const double gap = u01(rng);
    t += gap < 0.05 ? 0 : gap < 0.9 ? 33'333'333 : from_seconds(3.0 * u01(rng));
    obs.time_ns = t;
    obs.person_detected = u01(rng) > 0.02;
    const double noise = u01(rng) < 0.1 ? 0.5 : 0.02;  // occasional wild outliers
    for (int i = 0; i < 3; ++i) {
      auto& p = obs.position_m[static_cast<std::size_t>(i)];
      p = base + Eigen::Vector3d(0.3 * std::sin(1e-3 * step + i), 0.3 * i, 0.0) +
          noise * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      if (u01(rng) < 0.01) p.y() = std::numeric_limits<double>::quiet_NaN();
      obs.usable[static_cast<std::size_t>(i)] = u01(rng) > 0.3;
    }
    g_tracker.update(obs);
    if (!g_tracker.tracked()) continue;
    const auto& x = g_tracker.filter().x();
    const auto& p = g_tracker.filter().p();
    if (!x.allFinite() || !p.allFinite()) ++non_finite;
    Eigen::Matrix<double, 18, 18> l = p;
    if (!cholesky_lower_in_place(l)) ++non_spd;
  }
  EXPECT_EQ(non_finite, 0);
  EXPECT_EQ(non_spd, 0);
  EXPECT_GT(g_tracker.counters().updates, static_cast<std::uint32_t>(kSteps / 2));
  std::printf("steps %lld non_finite %lld non_spd %lld\n", static_cast<long long>(kSteps),
              static_cast<long long>(non_finite), static_cast<long long>(non_spd));
  EXPECT_GT(g_tracker.counters().gated_joints, 0u);
  EXPECT_GT(g_tracker.counters().nonfinite_inputs, 0u);
  RecordProperty("spd_repairs", static_cast<int>(g_tracker.ukf_counters().spd_repairs));
  std::printf("updates %u gated %u inits %u divergences %u spd_repairs %u resets %u\n",
              g_tracker.counters().updates, g_tracker.counters().gated_joints,
              g_tracker.counters().inits, g_tracker.counters().divergences,
              g_tracker.ukf_counters().spd_repairs, g_tracker.ukf_counters().spd_resets);
}

}  // namespace
}  // namespace aca::tracking
