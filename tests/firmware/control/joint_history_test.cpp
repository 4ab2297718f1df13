// The control cycle's joint history, read by the perception task at a frame's capture time.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "firmware/control/joint_history.hpp"

namespace aca {
namespace {

JointHistory g_history;  // 8 KB; zero-initialised like the one in ControlStorage

JointVector filled(double v) {
  return JointVector::Constant(v);
}

TEST(JointHistory, EmptyLeavesThePoseUntouched) {
  g_history.clear();
  JointVector q = filled(7.0);
  EXPECT_EQ(g_history.at(0, q), PoseLookup::kEmpty);
  EXPECT_EQ(q, filled(7.0));
}

TEST(JointHistory, InterpolatesBetweenSamplesAndClampsOutside) {
  g_history.clear();
  g_history.push(1000, filled(0.0));
  g_history.push(2000, filled(1.0));
  g_history.push(3000, filled(3.0));
  JointVector q;
  EXPECT_EQ(g_history.at(2500, q), PoseLookup::kInterpolated);
  EXPECT_DOUBLE_EQ(q[0], 2.0);
  EXPECT_EQ(g_history.at(1250, q), PoseLookup::kInterpolated);
  EXPECT_DOUBLE_EQ(q[5], 0.25);
  EXPECT_EQ(g_history.at(2000, q), PoseLookup::kInterpolated);  // exactly on a sample
  EXPECT_DOUBLE_EQ(q[3], 1.0);
  EXPECT_EQ(g_history.at(9000, q), PoseLookup::kClampedNewest);
  EXPECT_DOUBLE_EQ(q[0], 3.0);
  EXPECT_EQ(g_history.at(10, q), PoseLookup::kClampedOldest);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
}

TEST(JointHistory, HoldsTheLastCapacitySamplesOnly) {
  g_history.clear();
  const int n = static_cast<int>(JointHistory::kCapacity) + 50;
  for (int i = 0; i < n; ++i) g_history.push(i * 1000, filled(i));
  JointVector q;
  EXPECT_EQ(g_history.at(0, q), PoseLookup::kClampedOldest);
  EXPECT_DOUBLE_EQ(q[0], 50.0);  // the oldest still held
  EXPECT_EQ(g_history.at(100'500, q), PoseLookup::kInterpolated);
  EXPECT_DOUBLE_EQ(q[0], 100.5);
}

// A writer at full speed and a reader: every pose the reader gets is one the writer could have
// written at that time (all six joints from the same two samples, q = t / 1000 everywhere),
// never a mix of two pushes.
TEST(JointHistory, ConcurrentReadsAreNeverTorn) {
  g_history.clear();
  std::atomic<bool> stop{false};
  std::atomic<TimeNs> written{0};
  std::thread writer([&] {
    JointVector q;
    for (TimeNs t = 1; !stop.load(std::memory_order_relaxed); ++t) {
      for (int j = 0; j < kArmJoints; ++j) q[j] = static_cast<double>(t) + j * 1e6;
      g_history.push(t * 1000, q);
      written.store(t, std::memory_order_relaxed);
    }
  });
  while (written.load() < 10) std::this_thread::yield();
  int interpolated = 0, torn = 0, off_time = 0;
  for (int k = 0; k < 200'000; ++k) {
    const TimeNs t = (written.load(std::memory_order_relaxed) - 5) * 1000 + 500;
    JointVector q;
    const PoseLookup found = g_history.at(t, q);
    if (found == PoseLookup::kEmpty) continue;  // lapped again and again (a preempted reader)
    for (int j = 1; j < kArmJoints; ++j) {
      if (std::abs(q[j] - j * 1e6 - q[0]) > 1e-6) ++torn;
    }
    if (found == PoseLookup::kInterpolated) {
      ++interpolated;
      if (std::abs(q[0] - static_cast<double>(t) / 1000.0) > 1e-6) ++off_time;
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(off_time, 0);
  EXPECT_GT(interpolated, 1000);
}

}  // namespace
}  // namespace aca
