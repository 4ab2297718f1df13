#include "firmware/perception/stored_background.hpp"

#include <cmath>

#include "firmware/perception/perception_config.hpp"

namespace aca::perception {

const char* check_stored_background(const StoredBackground& b, int* bad_cell) {
  if (b.frames < 1 || b.frames > kMaxLearnFrames) return "frames out of range 1..10000";
  for (int cell = 0; cell < kGridCells; ++cell) {
    if (bad_cell != nullptr) *bad_cell = cell;
    const float mean = b.mean_mm[cell];
    const float var = b.var_mm2[cell];
    // Negated comparisons: a NaN fails them too.
    if (!(mean >= 0.0f && mean <= kMaxBackgroundMm)) return "cell mean not a depth in 0..10 m";
    if (!(var >= 0.0f && var <= kMaxBackgroundVarMm2)) return "cell variance not in 0..2.5e7 mm^2";
    if (b.valid[cell] > b.frames) return "cell has more readings than frames";
    if (b.valid[cell] > 0 && mean == 0.0f) return "cell with readings has no mean";
  }
  if (bad_cell != nullptr) *bad_cell = -1;
  return nullptr;
}

}  // namespace aca::perception
