#include "platform/config/tracking_config_reader.hpp"

namespace aca::config {

// [tracking] keys; ranges are sanity limits, the defaults are documented in
// firmware/tracking/tracking_config.hpp and docs/tracking.md.
void read_tracking_config(Section& s, TrackingConfig& out) {
  Section ukf = s.sub("ukf");
  ukf.doc(
         "scaled unscented transform alpha: lambda = alpha^2 (n + kappa) - n (spread of the sigma "
         "points)")
      .real("alpha", out.ukf.alpha, 1e-4, 1.0);
  ukf.doc("scaled unscented transform beta (2: optimal for Gaussians)")
      .real("beta", out.ukf.beta, 0.0, 10.0);
  ukf.doc("scaled unscented transform kappa (n + kappa > 0 at n = 90)")
      .real("kappa", out.ukf.kappa, -85.0, 100.0);  // n + kappa > 0 at n = 90
  ukf.finish();
  if (out.ukf.beta < out.ukf.alpha * out.ukf.alpha)
    s.error_at("ukf", "beta must be >= alpha^2 (keeps the predicted covariance PSD)");
  s.doc("hip centre position (eq. 20 is exact but for jerk)")
      .real("q_root_pos_m2ps", out.q_root_pos_m2ps, 0.0, 10.0);
  s.doc("hip centre velocity random walk ((m/s^2)^2 s)")
      .real("q_root_vel_m2ps3", out.q_root_vel_m2ps3, 0.0, 1e3);
  s.doc("torso joints: bone stretch and model error")
      .real("q_joint_pos_m2ps", out.q_joint_pos_m2ps, 0.0, 10.0);
  s.doc("theta (bone angular rate) random walk")
      .real("q_joint_rate_rad2ps3", out.q_joint_rate_rad2ps3, 0.0, 1e5);
  s.doc("real skeletons stretch limb bones (SDK feet: cm)")
      .real("q_limb_pos_m2ps", out.q_limb_pos_m2ps, 0.0, 10.0);
  s.doc("process noise of the limb joints' angular rates")
      .real("q_limb_rate_rad2ps3", out.q_limb_rate_rad2ps3, 0.0, 1e5);
  s.doc("lateral measurement sd of the torso and head joints (the initial value when adapted)")
      .real("meas_sd_m", out.meas_sd_m, 1e-4, 1.0);
  s.doc("lateral measurement sd of the limb joints (elbows, wrists, knees, feet)")
      .real("meas_sd_limb_m", out.meas_sd_limb_m, 1e-4, 1.0);
  s.doc("Adaptive joint jitter (Sage-Husa)").real("meas_adapt_s", out.meas_adapt_s, 0.0, 1e3);
  s.doc("adaptive jitter: lower clamp of a joint's lateral measurement sd")
      .real("meas_sd_min_m", out.meas_sd_min_m, 1e-4, 1.0);
  s.doc("adaptive jitter: upper clamp of a joint's lateral measurement sd")
      .real("meas_sd_max_m", out.meas_sd_max_m, 1e-4, 1.0);
  s.doc("measurement noise grows with depth as the Kinect's disparity quantisation does")
      .boolean("depth_noise_model", out.depth_noise_model);
  s.doc("joints below it are left out of the update")
      .real("min_confidence", out.min_confidence, 0.0, 1.0);
  s.doc("Initial uncertainty of a freshly (re)initialised state")
      .real("init_pos_sd_m", out.init_pos_sd_m, 1e-3, 5.0);
  s.doc("joints unseen at initialisation start at their parent")
      .real("init_unseen_pos_sd_m", out.init_unseen_pos_sd_m, 1e-3, 5.0);
  s.doc("initial sd of a fresh track's root velocity")
      .real("init_vel_sd_mps", out.init_vel_sd_mps, 1e-3, 20.0);
  s.doc("initial sd of a fresh track's joint rates")
      .real("init_rate_sd_radps", out.init_rate_sd_radps, 1e-3, 100.0);
  s.doc("Per-joint Mahalanobis gate (chi-square, 3 dof)")
      .real("gate_chi2", out.gate_chi2, 1.0, 1e4);
  s.doc("a joint rejected this many frames in a row is re-initialised")
      .integer_as("gate_reacquire_frames", out.gate_reacquire_frames, 1, 1000);
  s.doc("no detection for this long -> not tracked, re-init on return")
      .real("lost_timeout_s", out.lost_timeout_s, 0.05, 60.0);
  if (out.meas_sd_min_m > out.meas_sd_max_m)
    s.error_at("meas_sd_min_m", "must not exceed meas_sd_max_m");
  s.doc("predictions further ahead are clamped")
      .real("max_predict_ahead_s", out.max_predict_ahead_s, 0.0, 5.0);
  s.doc(
       "the predicted position assumes the rates decay as exp(-tau / predict_decay_s): human "
       "motion reverses within a few hundred ms")
      .real("predict_decay_s", out.predict_decay_s, 0.0, 100.0);
  s.doc(
       "a track without a measurement for longer than this is in a dropout (the guard's v_h falls "
       "back to ISO 13855's)")
      .real("dropout_gap_s", out.dropout_gap_s, 0.001, 5.0);
  s.doc("a gap longer than this is bridged in steps of this size")
      .real("max_step_s", out.max_step_s, 1e-3, 1.0);
  s.doc(
       "divergence: mean normalised innovation per measured scalar above this counts towards a "
       "re-init")
      .real("divergence_nis", out.divergence_nis, 1.0, 1e6);
  s.doc("divergence: this many consecutive updates above divergence_nis re-initialise the track")
      .integer_as("divergence_frames", out.divergence_frames, 1, 10000);
  s.doc("divergence: any joint position sd above this re-initialises the track")
      .real("max_pos_sd_m", out.max_pos_sd_m, 0.01, 100.0);
  s.doc("SPD repair: jitter added to the diagonal when a Cholesky factorisation fails")
      .real("spd_jitter", out.spd_jitter, 1e-15, 1e-3);
}

}  // namespace aca::config
