#include "firmware/perception/background_model.hpp"

#include <algorithm>
#include <cmath>

namespace aca::perception {
namespace {

constexpr std::uint16_t kValidCap = 60000;
// A cell with valid readings in fewer than half of the learning frames has no background: any
// reading there is something new.
constexpr float kMinValidFraction = 0.5f;
// Variance floor: a cell that read the same raw value in every learning frame still has the
// disparity quantisation as its noise.
constexpr float kMinSigmaMm = 2.0f;

}  // namespace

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

bool BackgroundModel::is_foreground(int cell, std::uint16_t z_mm,
                                    const PerceptionConfig& config) const {
  if (z_mm == hal::kNoDepth) return false;
  if (valid_[cell] < kMinValidFraction * std::min<int>(frames_, kValidCap)) return true;
  const float mean = mean_mm_[cell];
  const float margin =
      std::max({config.min_margin_mm, config.sigma_factor * std::sqrt(var_mm2_[cell]),
                config.quantisation_factor * disparity_step_mm(mean)});
  return mean - z_mm > margin;
}

void BackgroundModel::update(int cell, std::uint16_t z_mm, float alpha) {
  if (z_mm == hal::kNoDepth) return;
  if (valid_[cell] == 0) mean_mm_[cell] = z_mm;  // a cell that never had a reading adopts one
  if (valid_[cell] < kValidCap) ++valid_[cell];
  const float delta = z_mm - mean_mm_[cell];
  mean_mm_[cell] += alpha * delta;
  var_mm2_[cell] = std::max((1.0f - alpha) * (var_mm2_[cell] + alpha * delta * delta),
                            kMinSigmaMm * kMinSigmaMm);
}

void BackgroundModel::absorb(int cell, std::uint16_t z_mm, float alpha) {
  if (z_mm == hal::kNoDepth) return;
  if (valid_[cell] == 0) mean_mm_[cell] = z_mm;
  if (valid_[cell] < kValidCap) ++valid_[cell];
  mean_mm_[cell] += alpha * (z_mm - mean_mm_[cell]);
}

}  // namespace aca::perception
