// The two trackers' schedule (docs/tracking.md "Two tracks"): over a jittered two-person frame
// sequence a cycle runs parts of both trackers' steps only when the second's lag bound forces it
// (rarely: the old catch-up did so for every frame that came before his step began), and every
// second-track frame fused is fused within the lag his T_r counts (kSecondTrackLagCycles).
#include "firmware/control/two_track_schedule.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "firmware/tracking/human_tracker.hpp"

namespace aca {
namespace {

struct FakeMeasurement {
  bool person_detected = true;
  int frame = -1;
  int arrival_cycle = -1;
};

// Counts the filter parts it runs (a step: begin, then two continues; a frame without a person
// is no filter work, as in HumanTracker) and when each frame's step ends.
struct FakeTracker {
  int pending = 0;
  int parts = 0;  // this cycle's
  FakeMeasurement stepping;
  std::vector<FakeMeasurement> skipped;
  std::vector<int> fusion_lag;  // cycles from each fused frame's arrival to its fusion
  int cycle = 0;

  void begin_update(const FakeMeasurement& m) {
    while (pending > 0) continue_update();  // a new frame completes a pending step
    if (!m.person_detected) return;
    ++parts;
    pending = kUpdateParts - 1;
    stepping = m;
  }
  void continue_update() {
    if (pending == 0) return;
    ++parts;
    if (--pending == 0) fusion_lag.push_back(cycle - stepping.arrival_cycle);
  }
  bool update_pending() const { return pending > 0; }
  void skip_update(const FakeMeasurement& m) { skipped.push_back(m); }
};

// 30 Hz frames (8.33 cycles apart) whose arrival jitters by the simulated cameras' latency sd
// (8 ms, two cycles), clipped at three sigma, in order: many frames come a few cycles apart.
std::vector<int> jittered_arrivals(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 2.0);
  std::vector<int> arrival;
  for (int f = 0; f < frames; ++f) {
    const double j = std::clamp(jitter(rng), -6.0, 6.0);
    int c = static_cast<int>(20.0 + f * 250.0 / 30.0 + j);
    if (!arrival.empty()) c = std::max(c, arrival.back() + 1);
    arrival.push_back(c);
  }
  return arrival;
}

class TwoTrackScheduleSeeds : public ::testing::TestWithParam<unsigned> {};

TEST_P(TwoTrackScheduleSeeds, PartsOfBothStepsShareACycleOnlyForTheSecondsLagBound) {
  const std::vector<int> arrival = jittered_arrivals(3000, GetParam());
  FakeTracker first, second;
  TwoTrackSchedule<FakeTracker, FakeMeasurement> schedule;
  int superseded = 0, forced = 0, second_multi_part_cycles = 0, shared_cycles = 0;
  int close_frames = 0;
  std::size_t next = 0;
  for (int cycle = 0; cycle <= arrival.back() + 20; ++cycle) {
    first.cycle = second.cycle = cycle;
    first.parts = second.parts = 0;
    const bool frame = next < arrival.size() && arrival[next] == cycle;
    FakeMeasurement m;
    if (frame) {
      m.frame = static_cast<int>(next);
      m.arrival_cycle = cycle;
      if (next > 0 && cycle - arrival[next - 1] <= kUpdateParts) ++close_frames;
      ++next;
    }
    const TwoTrackCycle done = schedule.run_cycle(frame, m, m, first, second);
    superseded += done.superseded ? 1 : 0;
    forced += done.forced_part ? 1 : 0;
    if (second.parts > 1) ++second_multi_part_cycles;
    if (second.parts > 0 && first.parts > 0) {
      ++shared_cycles;
      EXPECT_TRUE(done.forced_part) << cycle;
    }
  }
  ASSERT_GT(close_frames, 30);  // the sequence does bring frames within kUpdateParts cycles
  EXPECT_EQ(second_multi_part_cycles, 0);
  // The old catch-up began the second's step in the first's cycle for every such frame.
  EXPECT_EQ(shared_cycles, forced);
  EXPECT_LT(forced, close_frames / 4) << close_frames;  // about one cycle in a thousand
  // The first's timing is that of a single track: each frame fused kUpdateParts - 1 cycles on,
  // unless the next frame came first and completed it.
  for (const int lag : first.fusion_lag) EXPECT_LE(lag, kUpdateParts - 1);
  ASSERT_FALSE(second.fusion_lag.empty());
  EXPECT_LE(*std::max_element(second.fusion_lag.begin(), second.fusion_lag.end()),
            kUpdateParts - 1 + kSecondTrackLagCycles);
  // Every frame is fused or skipped (replaced by the next), never lost without a word.
  EXPECT_EQ(static_cast<int>(second.skipped.size()), superseded);
  EXPECT_EQ(second.fusion_lag.size() + second.skipped.size(), arrival.size());
  EXPECT_GT(superseded, 0);
}

INSTANTIATE_TEST_SUITE_P(Jitter, TwoTrackScheduleSeeds, ::testing::Values(16u, 1u, 2u, 3u));

TEST(TwoTrackSchedule, AFrameWithoutASecondPersonIsNoWorkAndNotCountedWhenReplaced) {
  FakeTracker first, second;
  TwoTrackSchedule<FakeTracker, FakeMeasurement> schedule;
  FakeMeasurement person, nobody;
  nobody.person_detected = false;
  EXPECT_FALSE(schedule.run_cycle(true, person, nobody, first, second).superseded);
  EXPECT_FALSE(schedule.run_cycle(true, person, person, first, second).superseded);  // nobody
  EXPECT_EQ(second.skipped.size(), 1u);
  EXPECT_TRUE(schedule.run_cycle(true, person, person, first, second).superseded);
  EXPECT_TRUE(schedule.waiting());
  for (int c = 0; c < kUpdateParts; ++c) schedule.run_cycle(false, person, person, first, second);
  EXPECT_FALSE(schedule.waiting());
  EXPECT_TRUE(second.update_pending());
}

}  // namespace
}  // namespace aca
