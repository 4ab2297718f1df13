#pragma once
// The empty cell's background as commissioning stores it (platform/calibration/background_file):
// per grid cell the mean and variance of the valid depth readings (mm, mm^2) and how many frames
// had one, over `frames` learning frames. Boot restores it into the BackgroundModel instead of
// learning from the first frames, so a person in view at boot is foreground from the first
// frame. ~0.75 MB: a static, never on the stack.
#include <array>
#include <cstdint>

#include "firmware/perception/perception_grid.hpp"

namespace aca::perception {

// Readings the Kinect can give (core/kinect_disparity.hpp: raw 0..1083 -> 0.34-10 m, rounded).
inline constexpr float kMaxBackgroundMm = 10000.0f;
// The largest variance readings within 0..kMaxBackgroundMm can have ((range / 2)^2: a cell at an
// edge that flickers between near and far); above it a statistic is garbage.
inline constexpr float kMaxBackgroundVarMm2 = 0.25f * kMaxBackgroundMm * kMaxBackgroundMm;

struct StoredBackground {
  int frames = 0;  // learning frames the statistics are over, 1..kMaxLearnFrames
  std::array<float, kGridCells> mean_mm{};
  std::array<float, kGridCells> var_mm2{};
  std::array<std::uint16_t, kGridCells> valid{};  // frames with a reading, <= frames
};

// Why the statistics cannot be a background (nullptr: they can): frames out of range, a NaN, a
// mean or variance out of the sensor's range, more valid readings than frames. Fills the cell
// in *bad_cell when there is one.
const char* check_stored_background(const StoredBackground& b, int* bad_cell = nullptr);

}  // namespace aca::perception
