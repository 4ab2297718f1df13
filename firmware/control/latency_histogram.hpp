#pragma once
// Fixed-size histogram of execution or latency times with 1 us buckets, in the manner of
// cyclictest: min/max/mean exact, percentiles to bucket resolution, an overflow count for samples
// beyond the last bucket. No allocation; big instances belong in ACA_RT_STATE storage.
#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace aca {

template <int kBuckets>
class LatencyHistogram {
 public:
  static constexpr int kBucketCount = kBuckets;

  void reset() { *this = LatencyHistogram{}; }

  void add(TimeNs sample_ns) {
    if (sample_ns < 0) sample_ns = 0;
    const std::int64_t us = sample_ns / kNsPerUs;
    if (us >= kBuckets) {
      ++overflow_;
    } else {
      ++buckets_[static_cast<std::size_t>(us)];
    }
    if (count_ == 0 || sample_ns < min_ns_) min_ns_ = sample_ns;
    if (count_ == 0 || sample_ns > max_ns_) max_ns_ = sample_ns;
    sum_ns_ += sample_ns;
    ++count_;
  }

  std::uint64_t count() const { return count_; }
  std::uint64_t overflow() const { return overflow_; }
  TimeNs min_ns() const { return min_ns_; }
  TimeNs max_ns() const { return max_ns_; }
  double mean_ns() const { return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_) / count_; }
  std::uint32_t bucket(int us) const { return buckets_[static_cast<std::size_t>(us)]; }

  // Upper edge (ns) of the bucket holding the p-quantile (0 < p <= 1): a conservative figure.
  // Samples in the overflow count report the exact maximum.
  TimeNs percentile_ns(double p) const {
    if (count_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(p * static_cast<double>(count_) + 0.999999);
    std::uint64_t seen = 0;
    for (int us = 0; us < kBuckets; ++us) {
      seen += buckets_[static_cast<std::size_t>(us)];
      if (seen >= rank) {
        const TimeNs edge = static_cast<TimeNs>(us + 1) * kNsPerUs;
        return edge < max_ns_ ? edge : max_ns_;
      }
    }
    return max_ns_;
  }

 private:
  std::array<std::uint32_t, kBuckets> buckets_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  TimeNs min_ns_ = 0;
  TimeNs max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
};

}  // namespace aca
