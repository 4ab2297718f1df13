// The raw 11-bit disparity <-> mm model shared by the simulator, fakenect and perception.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kinect_disparity.hpp"

namespace aca::perception {
namespace {

TEST(KinectDisparity, KnownValues) {
  EXPECT_NEAR(raw_to_mm(0), 1000.0 / 3.33, 1e-9);
  EXPECT_NEAR(raw_to_mm(957), 1000.0 / (3.33 - 0.00307 * 957), 1e-9);  // ~2.55 m
  EXPECT_EQ(raw_to_mm(kRawNoReading), 0.0);
  EXPECT_EQ(raw_to_mm(kRawMaxValid + 1), 0.0);
  EXPECT_GT(raw_to_mm(kRawMaxValid), 100000.0);
  EXPECT_EQ(mm_to_raw(0.0), kRawNoReading);
  EXPECT_EQ(mm_to_raw(-5.0), kRawNoReading);
  EXPECT_EQ(mm_to_raw(NAN), kRawNoReading);
  EXPECT_EQ(mm_to_raw(250.0), kRawNoReading);  // nearer than d = 0
  EXPECT_EQ(mm_to_raw(1.0e6), kRawNoReading);  // beyond the last finite value
  static_assert(mm_to_raw(raw_to_mm(700)) == 700);
}

TEST(KinectDisparity, RoundTripIsExactOverTheSensorRange) {
  // Every raw value, through mm rounded to an integer (what a DepthFrame stores) and back.
  for (int raw = mm_to_raw(800.0); raw <= mm_to_raw(4000.0); ++raw) {
    const double mm = std::round(raw_to_mm(static_cast<std::uint16_t>(raw)));
    ASSERT_EQ(mm_to_raw(mm), raw) << mm;
  }
  // Any depth maps to the nearest raw value: within half a step.
  for (double mm = 800.0; mm <= 4000.0; mm += 0.37) {
    const std::uint16_t raw = mm_to_raw(mm);
    const double step = 0.00307 * mm * mm / 1000.0;
    ASSERT_NEAR(raw_to_mm(raw), mm, 0.5 * step * 1.01) << mm;
  }
}

}  // namespace
}  // namespace aca::perception
