#pragma once
// Robust skeleton tracking around the UKF, in the Kinect frame, for any joint tree:
// initialisation, NaN/Inf rejection, per-joint Mahalanobis gating, joint re-acquisition,
// lost/found, divergence detection, and predictions between frames.
//
// Timing (docs/tracking.md): the filter's posterior lives at the capture time of the last
// measurement; update() predicts it to the new capture time (dt = difference of capture times, so
// late and dropped frames need nothing special; gaps are bridged in steps <= max_step_s), and
// predict_to() only extrapolates the posterior's mean, never changing the filter, so a
// measurement that arrives after a few control cycles is still fused at its own time.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/time.hpp"
#include "firmware/tracking/skeleton_model.hpp"
#include "firmware/tracking/tracking_config.hpp"
#include "firmware/tracking/ukf.hpp"

namespace aca::tracking {

template <int J>
struct JointObservation {
  TimeNs time_ns = 0;
  bool person_detected = false;
  std::array<Eigen::Vector3d, J> position_m{};  // Kinect frame
  std::array<bool, J> usable{};                 // visible and confident enough
};

template <int J>
struct JointPrediction {
  bool tracked = false;
  TimeNs time_ns = 0;
  std::array<Eigen::Vector3d, J> position_m{};
  std::array<Eigen::Vector3d, J> velocity_mps{};
  std::array<Eigen::Matrix3d, J> position_cov_m2{};
  std::array<Eigen::Matrix3d, J> velocity_cov_m2ps2{};
};

struct TrackerCounters {
  std::uint32_t updates = 0;
  std::uint32_t nonfinite_inputs = 0;  // joints rejected for NaN/Inf coordinates
  std::uint32_t stale_inputs = 0;      // measurements older than the posterior
  std::uint32_t gated_joints = 0;      // joints rejected by the Mahalanobis gate
  std::uint32_t joint_reinits = 0;     // joints re-acquired after repeated rejection
  std::uint32_t inits = 0;             // (re)initialisations from a measurement
  std::uint32_t lost = 0;              // person declared lost
  std::uint32_t divergences = 0;       // divergence detector fired
  std::uint32_t nonfinite_states = 0;  // filter produced NaN/Inf (state reset)
  std::uint32_t update_failures = 0;   // innovation covariance not SPD (update skipped)
};

template <typename Tree>
class JointTracker {
 public:
  using Model = SkeletonModel<Tree>;
  using Filter = Ukf<Model>;
  static constexpr int J = Tree::kJoints;
  static constexpr int N = Model::kStateSize;
  static constexpr int M = Model::kMeasSize;
  using State = typename Filter::State;
  using Cov = typename Filter::Cov;

  void configure(const TrackingConfig& config) {
    cfg_ = config;
    ukf_.set_params(cfg_.ukf, cfg_.spd_jitter);
    initialized_ = false;
    pending_ = Pending::kNothing;
    skipped_time_ = 0;
    counters_ = TrackerCounters{};
  }

  bool tracked() const { return initialized_; }
  bool update_pending() const { return pending_ != Pending::kNothing; }
  TimeNs posterior_time() const { return t_post_; }
  const Filter& filter() const { return ukf_; }
  Filter& filter() { return ukf_; }
  const TrackerCounters& counters() const { return counters_; }
  const UkfCounters& ukf_counters() const { return ukf_.counters(); }

  // Fuses a measurement: time update to its capture time, then the measurement update.
  void update(const JointObservation<J>& obs_in) {
    begin_update(obs_in);
    finish_update();
  }

  // update() spread over three calls, for a control loop that runs one filter step over three
  // cycles so that no cycle pays for a whole step: begin_update() propagates the sigma points to
  // the capture time, the next continue_update() takes their moments (the prior), the one after
  // it fuses the measurement. Until the prior is complete the filter holds the posterior at the
  // previous capture time, then the prior at this one: consistent states that predict_to
  // extrapolates. A new measurement, and finish_update(), first complete the pending step.
  void begin_update(const JointObservation<J>& obs_in) {
    finish_update();
    obs_ = obs_in;
    reject_nonfinite(obs_);
    const int usable = count_usable(obs_);
    if (initialized_ && obs_.time_ns < t_post_) {
      ++counters_.stale_inputs;
      return;
    }
    if (!obs_.person_detected || usable == 0) {
      if (initialized_ && to_seconds(obs_.time_ns - last_seen_) > cfg_.lost_timeout_s) lose();
      return;
    }
    if (!initialized_ || to_seconds(obs_.time_ns - last_seen_) > cfg_.lost_timeout_s) {
      initialize(obs_);
      return;
    }
    last_dt_ = to_seconds(obs_.time_ns - t_post_);
    confirm_gap_s_ = last_dt_;
    if (skipped_time_ > t_post_ && last_dt_ <= 2.0 * cfg_.dropout_gap_s) {
      confirm_gap_s_ = to_seconds(obs_.time_ns - skipped_time_);
    }
    if (last_dt_ > 0.0) {
      begin_prediction(last_dt_);
      pending_ = Pending::kPriorMoments;
    } else {  // a frame at the posterior's own time: nothing to predict
      pending_ = Pending::kMeasurement;
    }
  }

  // One more part of the pending step (none: a no-op).
  void continue_update() {
    switch (pending_) {
      case Pending::kNothing:
        return;
      case Pending::kPriorMoments:
        ukf_.predict_moments(cov_tmp_);
        t_post_ = obs_.time_ns;
        pending_ = Pending::kMeasurement;
        return;
      case Pending::kMeasurement:
        pending_ = Pending::kNothing;
        fuse_measurement();
        return;
    }
  }

  // Completes the pending step, whatever part of it is left.
  void finish_update() {
    while (pending_ != Pending::kNothing) continue_update();
  }

  // A measurement the control loop's schedule leaves out (a newer frame replaced it before its
  // step began, docs/tracking.md "Two tracks"): the sensor saw the person, so it is no dropout
  // for the confirmation count, whose next gap is taken from it (one such frame between two fused
  // ones at most). Nothing else changes: the filter and the posterior's time are untouched, so
  // the guard's age rule still sees how old the estimate is. A frame without a usable detection
  // is a dropout all the same.
  void skip_update(const JointObservation<J>& obs) {
    if (!initialized_ || !obs.person_detected || obs.time_ns <= t_post_) return;
    for (int i = 0; i < J; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (obs.usable[k] && obs.position_m[k].allFinite()) {
        skipped_time_ = std::max(skipped_time_, obs.time_ns);
        return;
      }
    }
  }

  // Extrapolates the posterior to time t (clamped to [posterior, posterior + max ahead]).
  // Positions: the damped mean (extrapolate: human motion reverses within a few hundred ms).
  // Velocities: the filter's own model, eq. 15/20 at constant rates, differentiated at tau: the
  // mean of the velocity the model predicts, so unbiased under it. (The derivative of the damped
  // position is the rate times exp(-tau / predict_decay_s): 15-28 % low between 30 Hz frames and
  // near zero a latency and a dropout later.)
  void predict_to(TimeNs t, JointPrediction<J>& out) const {
    out.time_ns = t;
    out.tracked = initialized_ && to_seconds(t - last_seen_) <= cfg_.lost_timeout_s;
    if (!initialized_) return;
    const double tau = std::clamp(to_seconds(t - t_post_), 0.0, cfg_.max_predict_ahead_s);
    const State& x = ukf_.x();
    const Cov& p = ukf_.p();
    extrapolate(x, tau, pred_);
    constexpr double kH = 1e-3;  // velocity by central difference of the model itself
    propagate_steps(x, tau + kH, pred_hi_);
    propagate_steps(x, std::max(tau - kH, 0.0), pred_lo_);
    const double span = tau + kH - std::max(tau - kH, 0.0);
    for (int i = 0; i < J; ++i) {
      const int row = Model::pos_row(i);
      out.position_m[static_cast<std::size_t>(i)] = pred_.template segment<3>(row);
      out.velocity_mps[static_cast<std::size_t>(i)] =
          (pred_hi_.template segment<3>(row) - pred_lo_.template segment<3>(row)) / span;
    }
    // Linearised covariances: v_i = v1 + sum over the bones b_a on the path root -> i of
    // theta_a x b_a; cross-correlations between the terms are neglected. (The rates' random walk
    // over tau is left out: its densities are tuning values, q_limb_rate alone would add 1.5 m/s
    // of sd to a hand a 170 ms latency ahead, while the measured coverage of the posterior's own
    // sd is already conservative, docs/tracking.md "Velocity". The guard believes the velocity
    // only within a latency and a frame gap of the last measurement.)
    for (int i = 0; i < J; ++i) {
      Eigen::Matrix3d vel_cov = p.template block<3, 3>(3, 3);
      for (int a = i; a > 0; a = Model::parent(a)) {
        const Eigen::Vector3d bone = x.template segment<3>(Model::pos_row(a)) -
                                     x.template segment<3>(Model::pos_row(Model::parent(a)));
        const Eigen::Matrix3d skew = cross_matrix(bone);
        vel_cov += skew * p.template block<3, 3>(Model::rate_row(a), Model::rate_row(a)) *
                   skew.transpose();
      }
      const int row = Model::pos_row(i);
      const double q = pos_q_density(i);
      out.velocity_cov_m2ps2[static_cast<std::size_t>(i)] = vel_cov;
      out.position_cov_m2[static_cast<std::size_t>(i)] = p.template block<3, 3>(row, row) +
                                                         tau * tau * vel_cov +
                                                         tau * q * Eigen::Matrix3d::Identity();
    }
  }

  // How far the track can be trusted (the separation guard's v_h, docs/avoidance.md):
  // measurements fused in a row since the track (re)started, each within dropout_gap_s of the
  // one before (a longer gap, a re-initialisation or a divergence restarts the count), and the
  // consistency of the last update (its normalised innovation per measured scalar, the joints the
  // gate rejected).
  int consecutive_updates() const { return consecutive_updates_; }
  double last_nis_per_dof() const { return last_nis_per_dof_; }
  int last_gated_joints() const { return last_gated_joints_; }

  // The mean prediction tau ahead: eq. 15/20 with v1 and theta decaying as exp(-t / T), T =
  // predict_decay_s. Along a constant direction the travelled distance (or turned angle) is then
  // rate * T (1 - exp(-tau / T)): the same as constant rates over tau scaled by that / tau.
  void extrapolate(const State& x, double tau, State& y) const {
    const double t_decay = cfg_.predict_decay_s;
    if (t_decay <= 0.0 || tau <= 0.0) {
      propagate_steps(x, tau, y);
      return;
    }
    const double scale = t_decay * -std::expm1(-tau / t_decay) / tau;
    scaled_tmp_ = x;
    for (int i = 0; i < J; ++i) scaled_tmp_.template segment<3>(Model::rate_row(i)) *= scale;
    propagate_steps(scaled_tmp_, tau, y);
  }

  // The mean motion of eq. 15/20 over tau, in steps of at most max_step_s.
  void propagate_steps(const State& x, double tau, State& y) const {
    const int steps = std::max(1, static_cast<int>(std::ceil(tau / cfg_.max_step_s - 1e-9)));
    const double dt = tau / steps;
    y = x;
    for (int s = 0; s < steps; ++s) {
      step_tmp_ = y;
      Model::propagate(step_tmp_, dt, y);
    }
  }

 private:
  double rate_q_density(int i) const {
    return i == 0 ? cfg_.q_root_vel_m2ps3
                  : (Model::is_limb(i) ? cfg_.q_limb_rate_rad2ps3 : cfg_.q_joint_rate_rad2ps3);
  }

  double pos_q_density(int i) const {
    return i == 0 ? cfg_.q_root_pos_m2ps
                  : (Model::is_limb(i) ? cfg_.q_limb_pos_m2ps : cfg_.q_joint_pos_m2ps);
  }

  static Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
  }

  void reject_nonfinite(JointObservation<J>& obs) {
    for (int i = 0; i < J; ++i) {
      auto& use = obs.usable[static_cast<std::size_t>(i)];
      if (use && !obs.position_m[static_cast<std::size_t>(i)].allFinite()) {
        use = false;
        ++counters_.nonfinite_inputs;
      }
    }
  }

  static int count_usable(const JointObservation<J>& obs) {
    return static_cast<int>(std::count(obs.usable.begin(), obs.usable.end(), true));
  }

  void lose() {
    initialized_ = false;
    ++counters_.lost;
  }

  void initialize(const JointObservation<J>& obs) {
    State x = State::Zero();
    State var;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int n = 0;
    for (int i = 0; i < J; ++i) {
      if (!obs.usable[static_cast<std::size_t>(i)]) continue;
      centroid += obs.position_m[static_cast<std::size_t>(i)];
      ++n;
    }
    centroid /= n;
    for (int i = 0; i < J; ++i) {
      const bool seen = obs.usable[static_cast<std::size_t>(i)];
      const Eigen::Vector3d fallback =
          i == 0 ? centroid
                 : Eigen::Vector3d(x.template segment<3>(Model::pos_row(Model::parent(i))));
      x.template segment<3>(Model::pos_row(i)) =
          seen ? obs.position_m[static_cast<std::size_t>(i)] : fallback;
      const double sd = seen ? cfg_.init_pos_sd_m : cfg_.init_unseen_pos_sd_m;
      var.template segment<3>(Model::pos_row(i)).setConstant(sd * sd);
      const double rate_sd = i == 0 ? cfg_.init_vel_sd_mps : cfg_.init_rate_sd_radps;
      var.template segment<3>(Model::rate_row(i)).setConstant(rate_sd * rate_sd);
    }
    cov_tmp_ = var.asDiagonal();
    ukf_.reset(x, cov_tmp_);
    t_post_ = obs.time_ns;
    last_seen_ = obs.time_ns;
    initialized_ = true;
    skipped_time_ = obs.time_ns;
    consecutive_updates_ = 0;
    last_nis_per_dof_ = 0.0;
    last_gated_joints_ = 0;
    divergence_run_ = 0;
    gate_run_.fill(0);
    for (int i = 0; i < J; ++i) {
      const double sd = Model::is_limb(i) ? cfg_.meas_sd_limb_m : cfg_.meas_sd_m;
      jitter_var_[static_cast<std::size_t>(i)] = sd * sd;
    }
    ++counters_.inits;
  }

  // Saturating process noise: Q_k = spectral density * dt, but no diagonal grows past the
  // initial uncertainty (an occluded joint's rate cannot become arbitrarily wild).
  void build_q(double dt) {
    cov_tmp_.setZero();
    const Cov& p = ukf_.p();
    for (int i = 0; i < J; ++i) {
      const double pos_q = pos_q_density(i);
      const double pos_sd = cfg_.init_unseen_pos_sd_m;
      const double rate_q = rate_q_density(i);
      const double rate_sd = i == 0 ? cfg_.init_vel_sd_mps : cfg_.init_rate_sd_radps;
      for (int c = 0; c < 3; ++c) {
        const int pr = Model::pos_row(i) + c, rr = Model::rate_row(i) + c;
        cov_tmp_(pr, pr) = std::clamp(pos_sd * pos_sd - p(pr, pr), 0.0, pos_q * dt);
        cov_tmp_(rr, rr) = std::clamp(rate_sd * rate_sd - p(rr, rr), 0.0, rate_q * dt);
      }
    }
  }

  // The time update over gap_s > 0 in steps of at most max_step_s, all but the last step's
  // moments (continue_update() takes them).
  void begin_prediction(double gap_s) {
    const int steps = std::max(1, static_cast<int>(std::ceil(gap_s / cfg_.max_step_s - 1e-9)));
    const double dt = gap_s / steps;
    for (int s = 0; s < steps; ++s) {
      if (s > 0) ukf_.predict_moments(cov_tmp_);
      ukf_.model().set_dt(dt);
      build_q(dt);
      ukf_.predict_sigma_points();
    }
  }

  void fuse_measurement() {
    fill_measurement(obs_);
    gate(obs_);
    const double nis = ukf_.update_linear(z_, r_, mask_);
    ++counters_.updates;
    consecutive_updates_ = confirm_gap_s_ <= cfg_.dropout_gap_s ? consecutive_updates_ + 1 : 1;
    last_seen_ = obs_.time_ns;
    if (nis < 0.0) ++counters_.update_failures;
    check_health(nis);
  }

  void fill_measurement(const JointObservation<J>& obs) {
    r_.setZero();
    for (int i = 0; i < J; ++i) {
      const Eigen::Vector3d& p = obs.position_m[static_cast<std::size_t>(i)];
      const bool use = obs.usable[static_cast<std::size_t>(i)];
      const double base = jitter_var_[static_cast<std::size_t>(i)];
      double depth_var = 0.0;
      if (cfg_.depth_noise_model && use) {
        const double zr = p.z() - 0.4;
        const double sd = 1.2e-3 + 1.9e-3 * zr * zr;
        depth_var = sd * sd;
      }
      for (int c = 0; c < 3; ++c) {
        const int k = 3 * i + c;
        z_(k) = use ? p(c) : 0.0;
        r_(k, k) = base + (c == 2 ? depth_var : 0.0);
        mask_[static_cast<std::size_t>(k)] = use;
      }
    }
  }

  // Per-joint Mahalanobis test of the innovation against its 3x3 covariance.
  void gate(const JointObservation<J>& obs) {
    last_gated_joints_ = 0;
    const State& x = ukf_.x();
    const Cov& p = ukf_.p();
    for (int i = 0; i < J; ++i) {
      if (!obs.usable[static_cast<std::size_t>(i)]) continue;
      const int row = Model::pos_row(i);
      const Eigen::Vector3d innov = z_.template segment<3>(3 * i) - x.template segment<3>(row);
      const Eigen::Matrix3d s =
          p.template block<3, 3>(row, row) + r_.template block<3, 3>(3 * i, 3 * i);
      const Eigen::LLT<Eigen::Matrix3d> llt(s);
      const double d2 = llt.info() == Eigen::Success ? innov.dot(llt.solve(innov)) : 0.0;
      auto& run = gate_run_[static_cast<std::size_t>(i)];
      if (d2 <= cfg_.gate_chi2) {
        run = 0;
        adapt_jitter(i, innov, p.template block<3, 3>(row, row));
        continue;
      }
      ++counters_.gated_joints;
      ++last_gated_joints_;
      for (int c = 0; c < 3; ++c) mask_[static_cast<std::size_t>(3 * i + c)] = false;
      if (++run >= cfg_.gate_reacquire_frames) {
        reinit_joint(i, obs.position_m[static_cast<std::size_t>(i)]);
        run = 0;
      }
    }
  }

  // Sage-Husa estimate of the joint's lateral jitter from an accepted innovation e (before the
  // update): E[e e^T] = P_prior + R, so R ~ mean(e_x^2 + e_y^2 - P_xx - P_yy) / 2. Depth keeps its
  // range model on top. Clamped, so neither a lag burst nor a perfect fit can run away.
  void adapt_jitter(int i, const Eigen::Vector3d& innov, const Eigen::Matrix3d& p_prior) {
    if (cfg_.meas_adapt_s <= 0.0) return;
    const double w = std::min(1.0, last_dt_ / cfg_.meas_adapt_s);
    const double sample =
        0.5 * (innov.x() * innov.x() + innov.y() * innov.y() - p_prior(0, 0) - p_prior(1, 1));
    double& var = jitter_var_[static_cast<std::size_t>(i)];
    var = std::clamp((1.0 - w) * var + w * sample, cfg_.meas_sd_min_m * cfg_.meas_sd_min_m,
                     cfg_.meas_sd_max_m * cfg_.meas_sd_max_m);
  }

  // The joint really moved (or was mis-associated for long): restart its block from the
  // measurement, uncorrelated with the rest, which keeps P SPD.
  void reinit_joint(int i, const Eigen::Vector3d& position) {
    State& x = ukf_.x();
    Cov& p = ukf_.p();
    const int row = Model::pos_row(i);
    x.template segment<3>(row) = position;
    x.template segment<3>(Model::rate_row(i)).setZero();
    p.template middleRows<6>(row).setZero();
    p.template middleCols<6>(row).setZero();
    const double rate_sd = i == 0 ? cfg_.init_vel_sd_mps : cfg_.init_rate_sd_radps;
    for (int c = 0; c < 3; ++c) {
      p(row + c, row + c) = cfg_.init_pos_sd_m * cfg_.init_pos_sd_m;
      p(row + 3 + c, row + 3 + c) = rate_sd * rate_sd;
    }
    ++counters_.joint_reinits;
  }

  void check_health(double nis) {
    const State& x = ukf_.x();
    const Cov& p = ukf_.p();
    if (!x.allFinite() || !p.allFinite()) {
      ++counters_.nonfinite_states;
      initialize(obs_);
      return;
    }
    int used = 0;
    for (bool m : mask_) used += m ? 1 : 0;
    const double mean_nis = used > 0 ? nis / used : 0.0;
    last_nis_per_dof_ = mean_nis;
    divergence_run_ = mean_nis > cfg_.divergence_nis ? divergence_run_ + 1 : 0;
    double max_pos_var = 0.0;
    for (int i = 0; i < J; ++i)
      max_pos_var = std::max(
          max_pos_var, p.template block<3, 3>(Model::pos_row(i), Model::pos_row(i)).trace() / 3);
    if (divergence_run_ >= cfg_.divergence_frames ||
        max_pos_var > cfg_.max_pos_sd_m * cfg_.max_pos_sd_m) {
      ++counters_.divergences;
      initialize(obs_);
    }
  }

  Filter ukf_;
  TrackingConfig cfg_;
  JointObservation<J> obs_;
  typename Filter::Meas z_;
  typename Filter::MeasCov r_;
  typename Filter::MeasMask mask_;
  Cov cov_tmp_;
  mutable State pred_, pred_hi_, pred_lo_, step_tmp_, scaled_tmp_;
  std::array<int, J> gate_run_;
  std::array<double, J> jitter_var_;  // lateral measurement variance per joint (m^2)
  double last_dt_;
  double confirm_gap_s_ = 0.0;  // last_dt_, or from a skipped frame (skip_update)
  TrackerCounters counters_;
  TimeNs t_post_;
  TimeNs last_seen_;
  TimeNs skipped_time_ = 0;  // capture time of the newest frame skip_update() took
  int divergence_run_;
  int consecutive_updates_ = 0;
  double last_nis_per_dof_ = 0.0;
  int last_gated_joints_ = 0;
  bool initialized_;
  enum class Pending { kNothing, kPriorMoments, kMeasurement };
  Pending pending_ = Pending::kNothing;  // what is left of the step begin_update() started
};

}  // namespace aca::tracking
