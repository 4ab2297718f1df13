#include "platform/report/error_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace aca::report {

void ErrorHistogram::clear() {
  bins_.fill(0);
  sum_m_ = 0.0;
  count_ = 0;
}

void ErrorHistogram::add(double error_m) {
  if (!std::isfinite(error_m)) error_m = 1e9;
  const double mm = std::max(0.0, error_m * 1e3);
  const int bin = mm >= kBins ? kBins - 1 : static_cast<int>(mm);
  ++bins_[static_cast<std::size_t>(bin)];
  sum_m_ += std::min(error_m, 1e3);
  ++count_;
}

double ErrorHistogram::mean_mm() const {
  return count_ > 0 ? 1e3 * sum_m_ / static_cast<double>(count_) : -1.0;
}

double ErrorHistogram::median_mm() const {
  if (count_ == 0) return -1.0;
  const double half = 0.5 * static_cast<double>(count_);
  std::int64_t below = 0;
  for (int b = 0; b < kBins; ++b) {
    const std::int32_t n = bins_[static_cast<std::size_t>(b)];
    if (static_cast<double>(below + n) >= half && n > 0) {
      return b + (half - static_cast<double>(below)) / n;
    }
    below += n;
  }
  return kBins;
}

JointGroup joint_group(int joint) {
  switch (static_cast<Joint>(joint)) {
    case Joint::kRightElbow:
    case Joint::kRightWrist:
    case Joint::kLeftElbow:
    case Joint::kLeftWrist:
      return JointGroup::kArms;
    case Joint::kRightKnee:
    case Joint::kRightFoot:
    case Joint::kLeftKnee:
    case Joint::kLeftFoot:
      return JointGroup::kLegs;
    default:
      return JointGroup::kTorso;
  }
}

}  // namespace aca::report
