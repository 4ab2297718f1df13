#include "firmware/perception/background_model.hpp"

#include <algorithm>
#include <cmath>

namespace aca::perception {
void BackgroundModel::reset() {
  mean_mm_.fill(0.0f);
  var_mm2_.fill(0.0f);
  valid_.fill(0);
  frames_ = 0;
}

void BackgroundModel::learn(const std::array<std::uint16_t, kGridCells>& depth_mm) {
  ++frames_;
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t z = depth_mm[cell];
    if (z == hal::kNoDepth) continue;
    // Welford's running mean; var_mm2_ holds the sum of squared deviations until
    // finish_learning() normalises it.
    const float n = static_cast<float>(++valid_[cell]);
    const float delta = z - mean_mm_[cell];
    mean_mm_[cell] += delta / n;
    var_mm2_[cell] += delta * (z - mean_mm_[cell]);
  }
}

void BackgroundModel::finish_learning() {
  for (int cell = 0; cell < kGridCells; ++cell) {
    const float n = static_cast<float>(valid_[cell]);
    const float var = n > 1.0f ? var_mm2_[cell] / (n - 1.0f) : 0.0f;
    var_mm2_[cell] = std::max(var, kMinSigmaMm * kMinSigmaMm);
  }
}

}  // namespace aca::perception
