#pragma once
// Errors of one kind (a joint's, a group of joints') over a run in a fixed-size histogram of
// 1 mm bins, so that a report can give the median beside the mean without keeping the samples
// (the simulated cell's side: the firmware loop never sees it). Errors of 2 m and more share
// the last bin (their median is then "2000 mm or more").
#include <array>
#include <cstdint>

#include "core/skeleton.hpp"

namespace aca::report {

class ErrorHistogram {
 public:
  static constexpr int kBins = 2000;  // [0, 1) mm ... [1999, inf) mm

  void clear();
  void add(double error_m);
  std::int64_t count() const { return count_; }
  // -1 when empty.
  double mean_mm() const;
  // The middle sample's bin, interpolated linearly within it (1 mm resolution); -1 when empty.
  double median_mm() const;

 private:
  std::array<std::int32_t, kBins> bins_{};
  double sum_m_ = 0.0;
  std::int64_t count_ = 0;
};

// The joint groups the perception tables use (docs/perception.md): the torso (head, shoulder
// centre, shoulders, hip centre, hips), the arms (elbows, wrists), the legs (knees, feet).
enum class JointGroup : std::uint8_t { kTorso, kArms, kLegs };
inline constexpr int kJointGroupCount = 3;
inline constexpr std::array<const char*, kJointGroupCount> kJointGroupName = {"torso", "arms",
                                                                              "legs"};
JointGroup joint_group(int joint);

}  // namespace aca::report
