#include "firmware/perception/background_model.hpp"

#include <algorithm>
#include <cmath>

namespace aca::perception {
void BackgroundModel::reset() {
  mean_mm_.fill(0.0f);
  var_mm2_.fill(0.0f);
  valid_.fill(0);
  pending_mm_.fill(0.0f);
  pending_frames_.fill(0);
  frames_ = 0;
}

void BackgroundModel::save(StoredBackground& out) const {
  out.frames = frames_;
  out.mean_mm = mean_mm_;
  out.var_mm2 = var_mm2_;
  for (int cell = 0; cell < kGridCells; ++cell) {
    out.valid[cell] = static_cast<std::uint16_t>(std::min<int>(valid_[cell], frames_));
  }
}

void BackgroundModel::restore(const StoredBackground& in) {
  reset();
  frames_ = in.frames;
  mean_mm_ = in.mean_mm;
  valid_ = in.valid;
  for (int cell = 0; cell < kGridCells; ++cell) {
    var_mm2_[cell] = std::max(in.var_mm2[cell], kMinSigmaMm * kMinSigmaMm);
  }
}

BackgroundModel::Agreement BackgroundModel::agreement(
    const std::array<std::uint16_t, kGridCells>& depth_mm,
    const std::array<std::uint8_t, kGridCells>& ignore, const PerceptionConfig& config) const {
  Agreement a;
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t z = depth_mm[cell];
    if (z == hal::kNoDepth || ignore[cell] != 0 || !has_background(cell)) continue;
    ++a.compared;
    if (beyond_noise(cell, z - mean_mm_[cell], config)) ++a.farther;
  }
  return a;
}

void BackgroundModel::learn(const std::array<std::uint16_t, kGridCells>& depth_mm,
                            const std::array<std::uint8_t, kGridCells>& skip) {
  ++frames_;
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t z = depth_mm[cell];
    if (z == hal::kNoDepth || skip[cell] != 0) continue;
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
