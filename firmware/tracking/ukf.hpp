#pragma once
// Generic unscented Kalman filter on fixed state and measurement sizes (Du et al. 2018, eq. 1-14).
//
// Model requirements (see skeleton_model.hpp for the real one):
//   static constexpr int kStateSize, kMeasSize, kNonlinearRows;
//   static constexpr int kDependencyBlock;  // B: rows of f in block k = row / B depend only on
//       state rows in blocks <= k (a tree model whose parents precede their children; checked by
//       the oracle test). B = kStateSize declares no structure.
//   static constexpr std::array<int, kNonlinearRows> kNonlinearRow;  // rows of f that are not
//       affine; every other row of f must be affine in the state (checked by the oracle test)
//   void propagate_mean(const State& x, State& y0);                  // y0 = f(x); may cache
//   void propagate_pair(const State& x, const State& delta, int first_row, const State& y0,
//                       State& y_plus, State& y_minus);  // f(x + delta), f(x - delta); delta is
//       zero above first_row (it is a column of the lower Cholesky factor)
//   void measure(const State& x, Meas& z);                            // h(x)
//   static constexpr std::array<int, kMeasSize> kMeasuredRow;        // h(x)[k] =
//   x[kMeasuredRow[k]]
//       when the model's h is a row selection (enables update_linear)
//
// Time update (eq. 9-11), computed with the same sigma points and weights as the textbook but
// arranged around the central point Y0 = f(x): with D_i = Y_i - Y0, d = sum_i Wm_i D_i,
//   mean = Y0 + d,   P = W sum_i D_i D_i^T + (beta - alpha^2) d d^T + Q        (exact identity)
// and the pair (j+, j-) split into odd A_j = D_j+ - D_j- and even S_j = D_j+ + D_j- parts:
//   sum D D^T = (A A^T + S S^T) / 2,  S_j = 0 on affine rows.
// So only the non-linear rows need the even part, and P is PSD by construction when beta >=
// alpha^2. Since sigma point j perturbs the state only at rows >= j (a column of the lower
// Cholesky factor), A and S are zero above the block of column j: both are block-lower-
// triangular, and their products skip the known zeros (a third of the full product's work).
// Every product is done in column panels of kPanel so that Eigen's fixed-size blocking buffers
// stay small on the stack (docs/tracking.md has the measured stack use).
//
// No heap: every matrix is a member; the filter object must be static (ACA_RT_STATE).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "firmware/tracking/tracking_config.hpp"

namespace aca::tracking {

struct UkfCounters {
  std::uint32_t spd_repairs = 0;  // Cholesky failed: covariance repaired
  std::uint32_t spd_resets = 0;   // repair by jitter failed: covariance reset to its diagonal
};

// Cholesky factor in place (lower), unblocked, no allocation. Returns false if not SPD.
template <int K>
bool cholesky_lower_in_place(Eigen::Matrix<double, K, K>& a) {
  for (int j = 0; j < K; ++j) {
    double d = a(j, j) - a.row(j).head(j).squaredNorm();
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    const int below = K - j - 1;
    if (below > 0) {
      a.col(j).tail(below).noalias() -= a.bottomLeftCorner(below, j) * a.row(j).head(j).transpose();
      a.col(j).tail(below) /= d;
    }
  }
  return true;
}

template <typename Model>
class Ukf {
 public:
  static constexpr int N = Model::kStateSize;
  static constexpr int M = Model::kMeasSize;
  static constexpr int NL = Model::kNonlinearRows;
  static constexpr int kPanel = 16;  // columns per product panel: bounds Eigen's stack buffers
  static constexpr int kBlock = Model::kDependencyBlock;
  // Output columns per block-triangular panel: 6, 12 and 18 measured the same (two joints).
  static constexpr int kStructuredPanel = 12;
  using State = Eigen::Matrix<double, N, 1>;
  using Cov = Eigen::Matrix<double, N, N>;
  using Meas = Eigen::Matrix<double, M, 1>;
  using MeasCov = Eigen::Matrix<double, M, M>;
  using MeasMask = std::array<bool, M>;

  void set_params(const UkfParams& p, double spd_jitter) {
    const double lambda = p.alpha * p.alpha * (N + p.kappa) - N;
    scale_ = std::sqrt(N + lambda);
    wm0_ = lambda / (N + lambda);
    wc0_ = wm0_ + (1.0 - p.alpha * p.alpha + p.beta);
    w_ = 1.0 / (2.0 * (N + lambda));
    dd_coef_ = p.beta - p.alpha * p.alpha;
    jitter_ = spd_jitter;
  }
  double wm0() const { return wm0_; }
  double wc0() const { return wc0_; }
  double wi() const { return w_; }
  double scale() const { return scale_; }

  void reset(const State& x, const Cov& p) {
    x_ = x;
    p_ = p;
  }
  State& x() { return x_; }
  Cov& p() { return p_; }
  const State& x() const { return x_; }
  const Cov& p() const { return p_; }
  Model& model() { return model_; }
  const UkfCounters& counters() const { return counters_; }

  // Time update (eq. 9-11). The model must already know dt; q is the process noise Q_k.
  void predict(const Cov& q) {
    predict_sigma_points();
    predict_moments(q);
  }

  // The time update in two halves that a control loop can run in different cycles: the sigma
  // points through the model (the factor of P, 2N + 1 propagations), then their moments (the
  // products). Between them x() and p() are still the posterior (p() repaired if it was not SPD),
  // so an extrapolation from them stays consistent.
  void predict_sigma_points() {
    factor_covariance();
    model_.propagate_mean(x_, y0_);
    for (int j = 0; j < N; ++j) {
      delta_ = scale_ * l_.col(j);
      model_.propagate_pair(x_, delta_, j, y0_, y_plus_, y_minus_);
      a_.col(j) = y_plus_ - y_minus_;
      for (int r = 0; r < NL; ++r) {
        const int row = Model::kNonlinearRow[static_cast<std::size_t>(r)];
        s_(r, j) = (y_plus_(row) - y0_(row)) + (y_minus_(row) - y0_(row));
      }
    }
  }

  // q is the process noise Q_k of the step whose sigma points were propagated last.
  void predict_moments(const Cov& q) {
    d_nl_ = w_ * s_.rowwise().sum();
    x_ = y0_;
    for (int r = 0; r < NL; ++r) x_(Model::kNonlinearRow[static_cast<std::size_t>(r)]) += d_nl_(r);
    // P = W/2 (A A^T + S S^T) + (beta - alpha^2) d d^T + Q, lower triangle then mirrored.
    p_ = q;
    structured_rank_update_lower<state_row_end>(p_, a_, 0.5 * w_);
    snl_cov_.setZero();
    structured_rank_update_lower<nonlinear_row_end>(snl_cov_, s_, 0.5 * w_);
    snl_cov_.template triangularView<Eigen::Lower>() += dd_coef_ * d_nl_ * d_nl_.transpose();
    for (int c = 0; c < NL; ++c) {
      for (int r = c; r < NL; ++r) {
        const int rr = Model::kNonlinearRow[static_cast<std::size_t>(r)];
        const int cc = Model::kNonlinearRow[static_cast<std::size_t>(c)];
        if (rr >= cc) {
          p_(rr, cc) += snl_cov_(r, c);
        } else {
          p_(cc, rr) += snl_cov_(r, c);
        }
      }
    }
    mirror_lower(p_);
  }

  // Exact linear measurement update for a row-selection h (eq. 12-14 with h linear; equal to the
  // sigma-point update with sigma points redrawn from the predicted state, proven in a test).
  // Components with mask[k] == false are left out; sizes stay fixed. Returns the normalised
  // innovation squared of the used components (0 if none).
  double update_linear(const Meas& z, const MeasCov& r, const MeasMask& mask) {
    for (int k = 0; k < M; ++k) {
      const int row = Model::kMeasuredRow[static_cast<std::size_t>(k)];
      innovation_(k) = mask[static_cast<std::size_t>(k)] ? z(k) - x_(row) : 0.0;
      pht_.col(k) = p_.col(row);
    }
    for (int k = 0; k < M; ++k) {
      for (int c = 0; c < M; ++c)
        s_zz_(k, c) = pht_(Model::kMeasuredRow[static_cast<std::size_t>(k)], c) + r(k, c);
    }
    return apply_gain(mask);
  }

  // Textbook sigma-point measurement update (eq. 12-14) for any h, with sigma points redrawn from
  // the predicted state and covariance (so that Q enters the innovation covariance).
  double update_sigma(const Meas& z, const MeasCov& r, const MeasMask& mask) {
    factor_covariance();
    model_.measure(x_, z0_);
    zs_.col(0) = z0_;
    for (int j = 0; j < N; ++j) {
      delta_ = scale_ * l_.col(j);
      y_plus_ = x_ + delta_;
      model_.measure(y_plus_, z_tmp_);
      zs_.col(1 + j) = z_tmp_;
      y_plus_ = x_ - delta_;
      model_.measure(y_plus_, z_tmp_);
      zs_.col(1 + N + j) = z_tmp_;
    }
    z0_ = wm0_ * zs_.col(0) + w_ * zs_.rightCols(2 * N).rowwise().sum();
    s_zz_ = r;
    pht_.setZero();
    for (int i = 0; i < 2 * N + 1; ++i) {
      const double wc = i == 0 ? wc0_ : w_;
      z_tmp_ = zs_.col(i) - z0_;
      s_zz_.noalias() += wc * z_tmp_ * z_tmp_.transpose();
      if (i > 0) {
        const int j = (i - 1) % N;
        const double sign = i <= N ? 1.0 : -1.0;
        pht_.noalias() += (wc * sign * scale_) * l_.col(j) * z_tmp_.transpose();
      }
    }
    for (int k = 0; k < M; ++k)
      innovation_(k) = mask[static_cast<std::size_t>(k)] ? z(k) - z0_(k) : 0.0;
    return apply_gain(mask);
  }

  // Cholesky factor of the current covariance (lower); repairs P first if it is not SPD.
  const Cov& factor_covariance() {
    l_ = p_;
    if (cholesky_lower_in_place(l_)) return finish_factor();
    ++counters_.spd_repairs;
    mirror_lower(p_);
    const double mean_diag = std::fabs(p_.trace()) / N + 1e-300;
    for (double eps = jitter_; eps < 1e-2; eps *= 100.0) {
      l_ = p_;
      l_.diagonal().array() += eps * mean_diag;
      if (cholesky_lower_in_place(l_)) {
        p_.diagonal().array() += eps * mean_diag;
        return finish_factor();
      }
    }
    ++counters_.spd_resets;
    const State diag = p_.diagonal().cwiseAbs().cwiseMax(1e-12);
    p_ = diag.asDiagonal();
    l_ = diag.cwiseSqrt().asDiagonal();
    return l_;
  }

 private:
  const Cov& finish_factor() {
    l_.template triangularView<Eigen::StrictlyUpper>().setZero();
    return l_;
  }

  // End (exclusive) of the columns of A (resp. S) that can be non-zero in row r: sigma column j
  // leaves every block before j's block unchanged.
  static constexpr int block_end(int state_row) {
    return std::min(N, (state_row / kBlock + 1) * kBlock);
  }
  static constexpr int state_row_end(int r) { return block_end(r); }
  static constexpr int nonlinear_row_end(int r) {
    return block_end(Model::kNonlinearRow[static_cast<std::size_t>(r)]);
  }

  // Lower triangle of out += coef * m m^T where row r of m is zero from column RowEnd(r) on
  // (non-decreasing in r). Panel [c0, c1) of output columns needs rows >= c0 of m and only its
  // first RowEnd(c1 - 1) columns; the diagonal block's upper part is written too (mirrored later).
  template <auto RowEnd, int R, int C>
  static void structured_rank_update_lower(Eigen::Matrix<double, R, R>& out,
                                           const Eigen::Matrix<double, R, C>& m, double coef) {
    [&]<int... P>(std::integer_sequence<int, P...>) {
      (structured_panel<P * kStructuredPanel, std::min(R, (P + 1) * kStructuredPanel),
                        RowEnd(std::min(R, (P + 1) * kStructuredPanel) - 1)>(out, m, coef),
       ...);
    }
    (std::make_integer_sequence<int, (R + kStructuredPanel - 1) / kStructuredPanel>{});
  }
  template <int C0, int C1, int K, int R, int C>
  static void structured_panel(Eigen::Matrix<double, R, R>& out,
                               const Eigen::Matrix<double, R, C>& m, double coef) {
    constexpr int kRows = R - C0;
    constexpr int kCols = C1 - C0;
    out.template block<kRows, kCols>(C0, C0).noalias() +=
        coef * (m.template block<kRows, K>(C0, 0) * m.template block<kCols, K>(C0, 0).transpose());
  }

  // Lower triangle of out += coef * m m^T, in panels of kPanel columns.
  template <int R, int C>
  static void rank_update_lower(Eigen::Matrix<double, R, R>& out,
                                const Eigen::Matrix<double, R, C>& m, double coef) {
    constexpr int kFull = C / kPanel;
    for (int p = 0; p < kFull; ++p) {
      out.template selfadjointView<Eigen::Lower>().rankUpdate(
          m.template middleCols<kPanel>(p * kPanel), coef);
    }
    constexpr int kRest = C - kFull * kPanel;
    if constexpr (kRest > 0) {
      out.template selfadjointView<Eigen::Lower>().rankUpdate(m.template rightCols<kRest>(), coef);
    }
  }

  template <int R>
  static void mirror_lower(Eigen::Matrix<double, R, R>& m) {
    m.template triangularView<Eigen::StrictlyUpper>() = m.transpose();
  }

  // Shared tail of both updates: pht_ holds P H^T (N x M), s_zz_ the innovation covariance and
  // innovation_ the innovation. Masked components get a unit innovation variance, no
  // correlation and a zero gain, which is exactly "left out".
  double apply_gain(const MeasMask& mask) {
    for (int k = 0; k < M; ++k) {
      if (mask[static_cast<std::size_t>(k)]) continue;
      s_zz_.row(k).setZero();
      s_zz_.col(k).setZero();
      s_zz_(k, k) = 1.0;
      pht_.col(k).setZero();
    }
    if (!cholesky_lower_in_place(s_zz_)) return -1.0;  // caller counts and skips the update
    s_zz_.template triangularView<Eigen::StrictlyUpper>().setZero();
    // U = L^-1 (P H^T)^T (M x N), w = L^-1 innovation; x += U^T w, P -= U^T U.
    u_ = pht_.transpose();
    s_zz_.template triangularView<Eigen::Lower>().solveInPlace(u_);
    s_zz_.template triangularView<Eigen::Lower>().solveInPlace(innovation_);
    x_.noalias() += u_.transpose() * innovation_;
    ut_ = u_.transpose();
    rank_update_lower(p_, ut_, -1.0);
    mirror_lower(p_);
    return innovation_.squaredNorm();
  }

  Model model_;
  State x_, y0_, y_plus_, y_minus_, delta_;
  Cov p_, l_, a_;
  Eigen::Matrix<double, NL, N> s_;
  Eigen::Matrix<double, NL, 1> d_nl_;
  Eigen::Matrix<double, NL, NL> snl_cov_;
  Eigen::Matrix<double, N, M> pht_, ut_;
  Eigen::Matrix<double, M, N> u_;
  Eigen::Matrix<double, M, 2 * N + 1> zs_;
  Meas innovation_, z0_, z_tmp_;
  MeasCov s_zz_;
  UkfCounters counters_;
  double scale_, wm0_, wc0_, w_, dd_coef_, jitter_;
};

}  // namespace aca::tracking
