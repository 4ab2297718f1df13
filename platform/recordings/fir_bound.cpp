#include "platform/recordings/fir_bound.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace aca::recordings {
namespace {

constexpr int kCoords = 3 * kJointCount;
using Lags = Eigen::Matrix<double, kMaxFirTaps - 1, 1>;

// z(k - j) - z(k) of coordinate c for j = 1..taps-1 (the regressors), zero beyond taps.
Lags lags(const MocapPass& pass, std::size_t k, int c, int taps) {
  Lags x = Lags::Zero();
  const auto joint = static_cast<std::size_t>(c / 3);
  const double now = pass.measured[k].joint_kinect_m[joint](c % 3);
  for (int j = 1; j < taps; ++j)
    x(j - 1) = pass.measured[k - static_cast<std::size_t>(j)].joint_kinect_m[joint](c % 3) - now;
  return x;
}

double truth_minus_measured(const MocapPass& pass, std::size_t k, int c) {
  const auto joint = static_cast<std::size_t>(c / 3);
  return (*pass.truth)[pass.truth_frame[k]][joint](c % 3) -
         pass.measured[k].joint_kinect_m[joint](c % 3);
}

// The frames scored: past the warm-up and with taps - 1 earlier frames.
template <typename Visit>
void scored_frames(const MocapPass& pass, int taps, double warmup_s, Visit visit) {
  for (std::size_t k = static_cast<std::size_t>(taps - 1); k < pass.measured.size(); ++k)
    if (to_seconds(pass.measured[k].time_ns) >= warmup_s) visit(k);
}

}  // namespace

FirBound fir_bound(const BvhMotion& fit, const BvhMotion& test, int taps, const MocapNoise& noise,
                   double warmup_s, int fit_draws) {
  taps = std::clamp(taps, 1, kMaxFirTaps);
  using Normal = Eigen::Matrix<double, kMaxFirTaps - 1, kMaxFirTaps - 1>;
  std::vector<Normal> a(kCoords, Normal::Zero());
  std::vector<Lags> b(kCoords, Lags::Zero());
  for_each_mocap_pass(fit, noise, 1000, fit_draws, [&](const MocapPass& pass) {
    scored_frames(pass, taps, warmup_s, [&](std::size_t k) {
      for (int c = 0; c < kCoords; ++c) {
        const Lags x = lags(pass, k, c, taps);
        a[static_cast<std::size_t>(c)] += x * x.transpose();
        b[static_cast<std::size_t>(c)] += x * truth_minus_measured(pass, k, c);
      }
    });
  });
  // Unused lags get a unit diagonal (their b is zero, so their weight is zero).
  std::vector<Lags> w(kCoords);
  for (std::size_t c = 0; c < w.size(); ++c) {
    for (int j = taps - 1; j < kMaxFirTaps - 1; ++j) a[c](j, j) = 1.0;
    w[c] = a[c].ldlt().solve(b[c]);
  }
  double raw2 = 0, fir2 = 0;
  long joints = 0;
  for_each_mocap_pass(test, noise, noise.seed, noise.seeds, [&](const MocapPass& pass) {
    scored_frames(pass, taps, warmup_s, [&](std::size_t k) {
      for (int c = 0; c < kCoords; ++c) {
        const double e_raw = truth_minus_measured(pass, k, c);
        const double e_fir = e_raw - w[static_cast<std::size_t>(c)].dot(lags(pass, k, c, taps));
        raw2 += e_raw * e_raw;
        fir2 += e_fir * e_fir;
      }
      joints += kJointCount;
    });
  });
  FirBound r;
  r.frames = static_cast<int>(joints / kJointCount);
  r.rmse_raw_mm = joints > 0 ? 1e3 * std::sqrt(raw2 / joints) : 0.0;
  r.rmse_fir_mm = joints > 0 ? 1e3 * std::sqrt(fir2 / joints) : 0.0;
  return r;
}

}  // namespace aca::recordings
