#pragma once
// Back-projection of grid cells: the viewing ray of every cell column and row, so that a cell's
// point in the Kinect frame is (ray_x[col] z, ray_y[row] z, z).
#include <Eigen/Core>
#include <array>

#include "core/kinect_intrinsics.hpp"
#include "firmware/perception/perception_grid.hpp"

namespace aca::perception {

struct GridRays {
  std::array<float, kGridWidth> x;
  std::array<float, kGridHeight> y;

  void init(const KinectIntrinsics& k) {
    for (int c = 0; c < kGridWidth; ++c) x[c] = static_cast<float>((c * kGridStep - k.cx) / k.fx);
    for (int r = 0; r < kGridHeight; ++r) y[r] = static_cast<float>((r * kGridStep - k.cy) / k.fy);
  }
  Eigen::Vector3f point(int cell, float z_m) const {
    return {x[cell % kGridWidth] * z_m, y[cell / kGridWidth] * z_m, z_m};
  }
  // Area (m^2) a cell covers at depth z: kGridStep^2 pixels of (z/fx) x (z/fy).
  static float cell_area(const KinectIntrinsics& k, float z_m) {
    return static_cast<float>(kGridStep * kGridStep / (k.fx * k.fy)) * z_m * z_m;
  }
};

}  // namespace aca::perception
