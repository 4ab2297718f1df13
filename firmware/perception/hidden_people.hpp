#pragma once
// People who drop out of the depth view near the arm are held where they were last seen.
//
// Why: a depth camera sees surfaces, and a person can vanish from its output without leaving:
// behind another person (suite run 9: a third person at the arm, hidden behind the one standing
// between him and the Kinect), behind the arm, or into the self-filter while he touches it.
// Perception then reports nobody there, and a guard that believes it moves the arm into him.
// So each frame's person readings are matched with the previous frame's: a reading near the arm
// that is not found again is held as a person at his last point (his uncertainty grows at the
// worst-case walking speed while he is hidden) until the camera shows what became of him:
//   - a reading appears within his reach that no previous reading explains (he reappeared);
//   - the camera sees past his place (a reading farther than him: he has gone), or sees a person
//     candidate's surface there (he is in view again, in that candidate's reading).
// The self-filter's cells and anything nearer the camera than him (an occluder) keep him held:
// the camera cannot tell that he left. Fixed-size, no heap.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "core/kinect_intrinsics.hpp"
#include "core/nearest_slots.hpp"
#include "core/time.hpp"
#include "firmware/perception/arm_distance.hpp"
#include "firmware/perception/perception_config.hpp"
#include "firmware/perception/perception_grid.hpp"

namespace aca::perception {

// What perception made of the frame, cell by cell, for the see-past test.
struct GridView {
  const std::array<std::uint16_t, kGridCells>& depth_mm;
  const std::array<std::uint8_t, kGridCells>& mask;     // kCellBackground / Foreground / Robot
  const std::array<std::uint16_t, kGridCells>& labels;  // Segmentation::labels()
  const KinectIntrinsics& intrinsics;
};

struct HeldPerson {
  Eigen::Vector3f p_kinect_m = Eigen::Vector3f::Zero();
  TimeNs last_seen_ns = 0;
};

class HiddenPeople {
 public:
  static constexpr int kMaxHeld = kMaxUntrackedPeople;
  static constexpr int kMaxReadings = kMaxUntrackedPeople + 2;

  void reset();
  // seen_kinect_m: this frame's person readings (each person's nearest point to the arm), at
  // capture time now_ns; arm: the arm at that time; view: the frame's cells.
  void update(std::span<const Eigen::Vector3f> seen_kinect_m, TimeNs now_ns, const ArmDistance& arm,
              const GridView& view, const HiddenPeopleConfig& config);
  int count() const { return held_.size(); }
  const HeldPerson& held(int i) const { return held_[i]; }

 private:
  void release_reappeared(const Eigen::Vector3f& p_kinect_m, TimeNs now_ns,
                          const HiddenPeopleConfig& config);

  // More held than slots: the nearest to the arm when held keep theirs (the nearer are the danger).
  NearestSlots<HeldPerson, kMaxHeld> held_;
  std::array<Eigen::Vector3f, kMaxReadings> previous_{};
  int previous_count_ = 0;
  TimeNs previous_ns_ = 0;
};

// True when the view around p_kinect_m shows that no one hidden is there any more: every cell
// with a reading near its pixel reads farther than the point by more than margin_m, or a person
// candidate's surface or the background at its depth; none nearer, none of the self-filter's or
// a rejected piece's at its depth.
bool sees_past(const Eigen::Vector3f& p_kinect_m, const GridView& view, float margin_m);

}  // namespace aca::perception
