#include "firmware/drives/joint_units.hpp"

#include <cmath>
#include <limits>

namespace aca {

JointUnits::JointUnits(const JointDriveConfig& config)
    : rad_per_count_(static_cast<double>(config.direction) * 2.0 * M_PI /
                     (static_cast<double>(config.encoder_counts_per_rev) * config.gear_ratio)),
      offset_rad_(config.offset_rad) {}

std::int32_t JointUnits::counts_from_rad(double q_rad) const {
  const double counts = std::nearbyint((q_rad - offset_rad_) / rad_per_count_);
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  if (!(counts < kMax)) return std::numeric_limits<std::int32_t>::max();  // also NaN
  if (counts < kMin) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(counts);
}

double JointUnits::rad_from_counts(std::int32_t counts) const {
  return offset_rad_ + static_cast<double>(counts) * rad_per_count_;
}

}  // namespace aca
