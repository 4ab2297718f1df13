#pragma once
// Per-cell background depth statistics (mean and variance of valid readings) learned from the
// empty scene, then updated slowly (exponential forgetting) wherever no person was found, so
// that slow scene changes (a chair moved, a door) fade into the background. Zero-initialisable;
// a static member of Perception.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/perception/perception_config.hpp"
#include "firmware/perception/perception_grid.hpp"
#include "firmware/perception/stored_background.hpp"

namespace aca::perception {

// The per-cell tests and updates are inline: perception calls them once per cell per frame.
class BackgroundModel {
 public:
  static constexpr std::uint16_t kValidCap = 60000;
  // A cell with valid readings in fewer than half of the learning frames has no background: any
  // reading there is something new.
  static constexpr float kMinValidFraction = 0.5f;
  // Variance floor: a cell that read the same raw value in every learning frame still has the
  // disparity quantisation as its noise.
  static constexpr float kMinSigmaMm = 2.0f;

  void reset();
  // Learning phase: one frame (cell depths in mm, 0 = no reading); the cells where skip is
  // non-zero (a person candidate stands there) are not learned.
  void learn(const std::array<std::uint16_t, kGridCells>& depth_mm,
             const std::array<std::uint8_t, kGridCells>& skip);
  // Ends learning: from here on is_foreground() and update() may be used.
  void finish_learning();
  // The learned statistics, to store (commissioning), and back (boot; after
  // check_stored_background() passed): learning is then done.
  void save(StoredBackground& out) const;
  void restore(const StoredBackground& in);
  // How a frame agrees with the background: cells with a background and a reading, and of those
  // the ones that read farther than the background beyond its noise. Nothing in front of the
  // background makes a cell farther: only a moved camera or a changed cell does (an object taken
  // away, the arm moved off its learned pose).
  struct Agreement {
    int compared = 0;
    int farther = 0;
  };
  // Cells where ignore is non-zero are left out.
  Agreement agreement(const std::array<std::uint16_t, kGridCells>& depth_mm,
                      const std::array<std::uint8_t, kGridCells>& ignore,
                      const PerceptionConfig& config) const;
  // True when the reading z_mm of a cell is in front of its background: valid and nearer than
  // the background by the largest of the configured margins, or valid where the background
  // (almost) never had a reading.
  bool is_foreground(int cell, std::uint16_t z_mm, const PerceptionConfig& config) const {
    if (z_mm == hal::kNoDepth) return false;
    if (!has_background(cell)) return true;
    return beyond_noise(cell, mean_mm_[cell] - z_mm, config);
  }
  // The cell's background had a reading in at least kMinValidFraction of the frames.
  bool has_background(int cell) const {
    return valid_[cell] > 0 &&
           valid_[cell] >= kMinValidFraction * std::min<int>(frames_, kValidCap);
  }
  // A difference from the background (mm) larger than every margin: the cheap fixed one first
  // (most cells are background), the square root only for the cells that pass it.
  bool beyond_noise(int cell, float difference_mm, const PerceptionConfig& config) const {
    const float mean = mean_mm_[cell];
    return difference_mm > config.min_margin_mm &&
           difference_mm > config.quantisation_factor * disparity_step_mm(mean) &&
           difference_mm > config.sigma_factor * std::sqrt(var_mm2_[cell]);
  }
  // The cells [cell, cell + kBlock) at once when every one is plain background: a reading, a
  // learned background (enough valid readings) and not nearer than min_margin_mm, so that
  // is_foreground() is false for each. Then each gets update() (the same float operations in the
  // same order, a SIMD packet at a time) and the result is true; else nothing changed.
  // z_mm: the cells' readings as floats (the grid's uint16 mm, converted exactly).
  static constexpr int kBlock = Eigen::internal::packet_traits<float>::size;
  static_assert(kGridCells % kBlock == 0);
  bool update_if_background(int cell, const float* z_mm, const PerceptionConfig& config,
                            float alpha) {
    namespace pk = Eigen::internal;
    using Packet = pk::packet_traits<float>::type;
    const float min_valid = kMinValidFraction * std::min<int>(frames_, kValidCap);
    for (int k = 0; k < kBlock; ++k) {
      const std::uint16_t valid = valid_[cell + k];
      if (valid == 0 || valid < min_valid || valid >= kValidCap) return false;
    }
    const Packet z = pk::ploadu<Packet>(z_mm);
    const Packet mean = pk::ploadu<Packet>(&mean_mm_[cell]);
    const Packet no_reading = pk::pcmp_eq(z, pk::pset1<Packet>(0.0f));
    const Packet nearer = pk::pcmp_lt(pk::pset1<Packet>(config.min_margin_mm), pk::psub(mean, z));
    if (pk::predux_any(pk::por(no_reading, nearer))) return false;
    const Packet a = pk::pset1<Packet>(alpha);
    const Packet delta = pk::psub(z, mean);
    const Packet grown = pk::pmul(
        pk::pset1<Packet>(1.0f - alpha),
        pk::padd(pk::ploadu<Packet>(&var_mm2_[cell]), pk::pmul(pk::pmul(a, delta), delta)));
    const Packet floor = pk::pset1<Packet>(kMinSigmaMm * kMinSigmaMm);
    pk::pstoreu(&mean_mm_[cell], pk::padd(mean, pk::pmul(a, delta)));
    pk::pstoreu(&var_mm2_[cell], pk::pselect(pk::pcmp_lt(grown, floor), floor, grown));
    for (int k = 0; k < kBlock; ++k) ++valid_[cell + k];
    return true;
  }
  // Update of a background cell (mean and variance, weight alpha).
  void update(int cell, std::uint16_t z_mm, float alpha) {
    if (z_mm == hal::kNoDepth) return;
    if (valid_[cell] == 0) mean_mm_[cell] = z_mm;  // a cell that never had a reading adopts one
    if (valid_[cell] < kValidCap) ++valid_[cell];
    const float delta = z_mm - mean_mm_[cell];
    mean_mm_[cell] += alpha * delta;
    var_mm2_[cell] = std::max((1.0f - alpha) * (var_mm2_[cell] + alpha * delta * delta),
                              kMinSigmaMm * kMinSigmaMm);
  }
  // A lasting static change (an object put down, a chair moved; never a person: the caller
  // passes only foreground that is no person candidate): the cell's reading is taken as its
  // background once it has stayed within noise of itself for `frames_needed` frames. Until then
  // it is foreground (an obstacle). A reading that moves restarts the count.
  void absorb_if_lasting(int cell, std::uint16_t z_mm, int frames_needed,
                         const PerceptionConfig& config) {
    const float pending = pending_mm_[cell];
    const float step = std::fabs(z_mm - pending);
    const bool same = pending_frames_[cell] > 0 &&
                      step <= std::max(config.min_margin_mm,
                                       config.quantisation_factor * disparity_step_mm(pending));
    if (!same) {
      pending_mm_[cell] = z_mm;
      pending_frames_[cell] = 1;
      return;
    }
    if (pending_frames_[cell] < kValidCap) ++pending_frames_[cell];
    if (pending_frames_[cell] < frames_needed) return;
    mean_mm_[cell] = pending;
    var_mm2_[cell] = std::max(var_mm2_[cell], kMinSigmaMm * kMinSigmaMm);
    valid_[cell] = static_cast<std::uint16_t>(std::min<int>(frames_, kValidCap));
    pending_frames_[cell] = 0;
  }
  // The cell is background or a person's: a pending change starts again from nothing.
  void forget_pending(int cell) { pending_frames_[cell] = 0; }
  int pending_frames(int cell) const { return pending_frames_[cell]; }
  int frames_learned() const { return frames_; }
  float mean_mm(int cell) const { return mean_mm_[cell]; }
  float var_mm2(int cell) const { return var_mm2_[cell]; }

 private:
  std::array<float, kGridCells> mean_mm_;
  std::array<float, kGridCells> var_mm2_;
  std::array<std::uint16_t, kGridCells> valid_;  // valid readings seen (saturating)
  std::array<float, kGridCells> pending_mm_;     // a lasting change's reading (absorb_if_lasting)
  std::array<std::uint16_t, kGridCells> pending_frames_;  // ... for this many frames
  int frames_;
};

}  // namespace aca::perception
