// Stack use of one tracker step and of Eigen's own fixed-size LLT / product at n = 90, measured by
// painting a thread's stack and finding the high-water mark. The numbers go to docs/tracking.md.
#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "core/rt_state.hpp"
#include "tests/firmware/tracking/tracker_fixture.hpp"

namespace aca {
namespace {

constexpr std::size_t kStackBytes = 4 << 20;
constexpr unsigned char kPaint = 0xA5;

// Runs fn on a fresh thread whose stack is painted; returns the bytes of stack it touched.
template <typename Fn>
std::size_t stack_high_water(Fn fn) {
  std::vector<unsigned char> stack(kStackBytes, kPaint);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, stack.data(), stack.size());
  pthread_t thread;
  auto trampoline = [](void* arg) -> void* {
    (*static_cast<Fn*>(arg))();
    return nullptr;
  };
  EXPECT_EQ(pthread_create(&thread, &attr, trampoline, &fn), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  std::size_t untouched = 0;  // the stack grows down: count paint from the low end
  while (untouched < stack.size() && stack[untouched] == kPaint) ++untouched;
  return stack.size() - untouched;
}

ACA_RT_STATE HumanTracker g_tracker;
ACA_RT_STATE Eigen::Matrix<double, 90, 90> g_p;
ACA_RT_STATE Eigen::LLT<Eigen::Matrix<double, 90, 90>> g_llt;
ACA_RT_STATE Eigen::Matrix<double, 90, 181> g_a;
ACA_RT_STATE Eigen::Matrix<double, 181, 90> g_b;

TEST(Stack, TrackerStepAndEigenKernels) {
  std::mt19937 rng(5);
  const std::size_t baseline = stack_high_water([] {});
  g_tracker.configure(TrackingConfig{}, base_from_kinect(CameraMount{}));
  g_tracker.update(test::walker_measurement(0, rng));
  const SkeletonMeasurement m = test::walker_measurement(1, rng);
  const std::size_t step = stack_high_water([&] {
    g_tracker.update(m);
    g_tracker.predict_to(m.time_ns + 10 * kNsPerMs);
  });
  g_a.setRandom();
  g_b = g_a.transpose();
  g_p = g_a * g_b;
  const std::size_t llt = stack_high_water([] { g_llt.compute(g_p); });
  const std::size_t product = stack_high_water([] { g_p.noalias() = g_a * g_b; });
  std::printf(
      "stack bytes: empty thread %zu, tracker update+predict %zu, Eigen LLT<90> %zu, "
      "Eigen 90x181*181x90 %zu\n",
      baseline, step, llt, product);
  RecordProperty("tracker_step_stack_bytes", static_cast<int>(step));
  EXPECT_LT(step, 64u * 1024u);  // far inside the control thread's 1 MB prefaulted stack
  EXPECT_GT(product, step);      // the reason products are done in panels
}

}  // namespace
}  // namespace aca
