#include <gtest/gtest.h>

#include <thread>

#include "firmware/control/latency_histogram.hpp"
#include "core/spsc_ring.hpp"
#include "firmware/control/telemetry.hpp"

namespace aca {
namespace {

TEST(LatencyHistogram, ExactExtremesAndBucketPercentiles) {
  LatencyHistogram<100> h;
  for (int us = 1; us <= 100; ++us) h.add(us * kNsPerUs - 500);  // 0.5, 1.5, ... 99.5 us
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.min_ns(), 500);
  EXPECT_EQ(h.max_ns(), 99'500);
  EXPECT_NEAR(h.mean_ns(), 50'000, 1e-9);
  EXPECT_EQ(h.percentile_ns(0.50), 50 * kNsPerUs);  // upper edge of the 50th sample's bucket
  EXPECT_EQ(h.percentile_ns(0.99), 99 * kNsPerUs);
  EXPECT_EQ(h.overflow(), 0u);
}

TEST(LatencyHistogram, OverflowCountsAndReportsTheMaximum) {
  LatencyHistogram<10> h;
  h.add(5 * kNsPerUs);
  h.add(50 * kNsPerUs);
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.percentile_ns(1.0), 50 * kNsPerUs);
  EXPECT_EQ(h.percentile_ns(0.5), 6 * kNsPerUs);
}

TEST(SpscRing, FullRingDropsAndCounts) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 6; ++i) ring.push(i);
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_EQ(ring.dropped(), 2u);
  int v = -1;
  ASSERT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 0);
}

TEST(SpscRing, TwoThreadsSeeEveryItemInOrder) {
  static SpscRing<std::uint64_t, 1024> ring;
  constexpr std::uint64_t kItems = 200000;
  std::thread producer([] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (ring.push(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  while (expected < kItems) {
    std::uint64_t v;
    if (ring.pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  }
  producer.join();
  // push() counts a refused push as dropped; the producer retried each one, so none was lost.
  EXPECT_EQ(expected, kItems);
}

TEST(TelemetryHash, CoversDecidedFieldsOnly) {
  TelemetryRecord a;
  a.q_cmd_rad[3] = 0.25;
  TelemetryRecord b = a;
  b.compute_ns = 12345;  // measured: must not change the hash
  b.stage_ns[2] = 99;
  EXPECT_EQ(hash_decided(a, kHashSeed), hash_decided(b, kHashSeed));
  b.q_cmd_rad[3] = 0.2500001;  // decided: must change it
  EXPECT_NE(hash_decided(a, kHashSeed), hash_decided(b, kHashSeed));
}

}  // namespace
}  // namespace aca
