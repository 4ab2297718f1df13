#pragma once
// Per-cell background depth statistics (mean and variance of valid readings) learned from the
// empty scene, then updated slowly (exponential forgetting) wherever no person was found, so
// that slow scene changes (a chair moved, a door) fade into the background. Zero-initialisable;
// a static member of Perception.
#include <array>
#include <cstdint>

#include "firmware/perception/perception_config.hpp"
#include "firmware/perception/perception_grid.hpp"

namespace aca::perception {

class BackgroundModel {
 public:
  void reset();
  // Learning phase: one empty-scene frame (cell depths in mm, 0 = no reading).
  void learn(const std::array<std::uint16_t, kGridCells>& depth_mm);
  // Ends learning: from here on is_foreground() and update() may be used.
  void finish_learning();
  // True when the reading z_mm of a cell is in front of its background: valid and nearer than
  // the background by the largest of the configured margins, or valid where the background
  // (almost) never had a reading.
  bool is_foreground(int cell, std::uint16_t z_mm, const PerceptionConfig& config) const;
  // Update of a background cell (mean and variance, weight alpha).
  void update(int cell, std::uint16_t z_mm, float alpha);
  // Slow absorption of a foreground cell that is not a person (an object put down): the mean
  // only, so the variance, and with it the foreground margin, is not inflated by the jump.
  void absorb(int cell, std::uint16_t z_mm, float alpha);
  int frames_learned() const { return frames_; }
  float mean_mm(int cell) const { return mean_mm_[cell]; }

 private:
  std::array<float, kGridCells> mean_mm_;
  std::array<float, kGridCells> var_mm2_;
  std::array<std::uint16_t, kGridCells> valid_;  // valid readings seen (saturating)
  int frames_;
};

}  // namespace aca::perception
