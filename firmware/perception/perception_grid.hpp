#pragma once
// Perception works on every second pixel of every second row of the 640x480 depth image: a
// 320x240 grid of cells. At the Kinect's range (0.8-4 m) two pixels span 3-14 mm, far below the
// size of a limb, and the per-frame work drops fourfold.
#include <cstdint>

#include "hal/depth_camera.hpp"

namespace aca::perception {

inline constexpr int kGridStep = 2;
inline constexpr int kGridWidth = hal::kDepthWidth / kGridStep;
inline constexpr int kGridHeight = hal::kDepthHeight / kGridStep;
inline constexpr int kGridCells = kGridWidth * kGridHeight;

// Image pixel of a cell (its column and row in the 640x480 frame).
constexpr int cell_col(int cell) {
  return (cell % kGridWidth) * kGridStep;
}
constexpr int cell_row(int cell) {
  return (cell / kGridWidth) * kGridStep;
}
constexpr int pixel_of_cell(int cell) {
  return cell_row(cell) * hal::kDepthWidth + cell_col(cell);
}

// Depth quantisation of the Kinect's disparity (kinect_disparity.hpp): one raw step spans
// 0.00307 z^2 m, i.e. 3.07e-6 z^2 in mm for z in mm.
constexpr float disparity_step_mm(float z_mm) {
  return 3.07e-6f * z_mm * z_mm;
}

}  // namespace aca::perception
