#include "platform/config/tracking_config_reader.hpp"

namespace aca::config {

// [tracking] keys; ranges are sanity limits, the defaults are documented in
// firmware/tracking/tracking_config.hpp and docs/tracking.md.
void read_tracking_config(Section& s, TrackingConfig& out) {
  Section ukf = s.sub("ukf");
  ukf.real("alpha", out.ukf.alpha, 1e-4, 1.0);
  ukf.real("beta", out.ukf.beta, 0.0, 10.0);
  ukf.real("kappa", out.ukf.kappa, -85.0, 100.0);  // n + kappa > 0 at n = 90
  ukf.finish();
  if (out.ukf.beta < out.ukf.alpha * out.ukf.alpha)
    s.error_at("ukf", "beta must be >= alpha^2 (keeps the predicted covariance PSD)");
  s.real("q_root_pos_m2ps", out.q_root_pos_m2ps, 0.0, 10.0);
  s.real("q_root_vel_m2ps3", out.q_root_vel_m2ps3, 0.0, 1e3);
  s.real("q_joint_pos_m2ps", out.q_joint_pos_m2ps, 0.0, 10.0);
  s.real("q_joint_rate_rad2ps3", out.q_joint_rate_rad2ps3, 0.0, 1e5);
  s.real("q_limb_pos_m2ps", out.q_limb_pos_m2ps, 0.0, 10.0);
  s.real("q_limb_rate_rad2ps3", out.q_limb_rate_rad2ps3, 0.0, 1e5);
  s.real("meas_sd_m", out.meas_sd_m, 1e-4, 1.0);
  s.real("meas_sd_limb_m", out.meas_sd_limb_m, 1e-4, 1.0);
  s.real("meas_adapt_s", out.meas_adapt_s, 0.0, 1e3);
  s.real("meas_sd_min_m", out.meas_sd_min_m, 1e-4, 1.0);
  s.real("meas_sd_max_m", out.meas_sd_max_m, 1e-4, 1.0);
  s.boolean("depth_noise_model", out.depth_noise_model);
  s.real("min_confidence", out.min_confidence, 0.0, 1.0);
  s.real("init_pos_sd_m", out.init_pos_sd_m, 1e-3, 5.0);
  s.real("init_unseen_pos_sd_m", out.init_unseen_pos_sd_m, 1e-3, 5.0);
  s.real("init_vel_sd_mps", out.init_vel_sd_mps, 1e-3, 20.0);
  s.real("init_rate_sd_radps", out.init_rate_sd_radps, 1e-3, 100.0);
  s.real("gate_chi2", out.gate_chi2, 1.0, 1e4);
  s.integer_as("gate_reacquire_frames", out.gate_reacquire_frames, 1, 1000);
  s.real("lost_timeout_s", out.lost_timeout_s, 0.05, 60.0);
  if (out.meas_sd_min_m > out.meas_sd_max_m)
    s.error_at("meas_sd_min_m", "must not exceed meas_sd_max_m");
  s.real("max_predict_ahead_s", out.max_predict_ahead_s, 0.0, 5.0);
  s.real("predict_decay_s", out.predict_decay_s, 0.0, 100.0);
  s.real("dropout_gap_s", out.dropout_gap_s, 0.001, 5.0);
  s.real("max_step_s", out.max_step_s, 1e-3, 1.0);
  s.real("divergence_nis", out.divergence_nis, 1.0, 1e6);
  s.integer_as("divergence_frames", out.divergence_frames, 1, 10000);
  s.real("max_pos_sd_m", out.max_pos_sd_m, 0.01, 100.0);
  s.real("spd_jitter", out.spd_jitter, 1e-15, 1e-3);
}

}  // namespace aca::config
