#pragma once
// Encoder counts <-> joint radians for one joint (gear ratio, direction, offset from the config).
#include <cstdint>

#include "firmware/drives/drive_config.hpp"

namespace aca {

class JointUnits {
 public:
  JointUnits() = default;
  explicit JointUnits(const JointDriveConfig& config);

  // Rounds to the nearest count and saturates at the int32 range.
  std::int32_t counts_from_rad(double q_rad) const;
  double rad_from_counts(std::int32_t counts) const;
  // Rates and differences (no offset).
  double rad_per_count() const { return rad_per_count_; }
  double counts_per_rad() const { return 1.0 / rad_per_count_; }

 private:
  double rad_per_count_ = 1.0;  // signed: includes the direction
  double offset_rad_ = 0.0;
};

}  // namespace aca
