#pragma once
// A yardstick for the tracker on mocap (docs/tracking.md, "Why the accuracy targets are not
// reached"): the best causal linear time-invariant filter of each coordinate's own measurements,
//   x_hat(k) = z(k) + sum_{j=1}^{taps-1} w_j (z(k - j) - z(k))   (weights sum to one: an offset
//   passes),
// with w fitted by least squares, per coordinate, to the truth of the clip `fit` over fit_draws
// noise draws (seeds 1000...), then applied to the evaluation's own draws of `test` (the passes
// and frames evaluate_mocap scores). Fitted on the clip it is tested on, it knows the clip's
// motion: an optimistic bound on what temporal filtering of one coordinate can reach.
#include "platform/recordings/bvh.hpp"
#include "platform/recordings/track_eval.hpp"

namespace aca::recordings {

struct FirBound {
  int frames = 0;
  double rmse_raw_mm = 0, rmse_fir_mm = 0;
};

FirBound fir_bound(const BvhMotion& fit, const BvhMotion& test, int taps,
                   const MocapNoise& noise = {}, double warmup_s = 0.3, int fit_draws = 200);

inline constexpr int kMaxFirTaps = 16;

}  // namespace aca::recordings
