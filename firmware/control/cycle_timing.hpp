#pragma once
// Per-stage and whole-cycle execution-time statistics, plus wake-up latency and overruns.
// One instance lives in ACA_RT_STATE storage (about 130 KB of histograms).
#include <array>

#include "firmware/control/latency_histogram.hpp"
#include "firmware/control/stage.hpp"

namespace aca {

// 1 us buckets up to 20 ms: five 4 ms periods, so even a badly overrunning cycle is resolved.
inline constexpr int kTimingBuckets = 20'000;
using CycleHistogram = LatencyHistogram<kTimingBuckets>;

struct CycleTiming {
  std::array<CycleHistogram, kStageCount> stage;
  CycleHistogram compute;       // whole cycle, first stage start to last stage end
  CycleHistogram wake_latency;  // actual minus intended wake-up (box; 0 in the lockstep sim)
  std::uint64_t overruns = 0;   // cycles whose compute time exceeded the period

  void reset() {
    for (auto& h : stage) h.reset();
    compute.reset();
    wake_latency.reset();
    overruns = 0;
  }
};

}  // namespace aca
