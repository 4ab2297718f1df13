#pragma once
// Configuration of the skeleton tracker (UKF parameters, noise, gating). Defaults are justified in
// docs/tracking.md; platform/config/tracking_config_reader.cpp reads the [tracking] table.

namespace aca {

struct UkfParams {
  // Scaled unscented transform (eq. 1): lambda = alpha^2 (n + kappa) - n. alpha = 0.5 keeps the
  // sigma points within ~4.7 sigma at n = 90 (the rotation of eq. 15 is mildly non-linear over one
  // frame); beta = 2 is optimal for Gaussians and, being >= alpha^2, keeps the predicted
  // covariance positive semi-definite by construction (docs/tracking.md).
  double alpha = 0.5;
  double beta = 2.0;
  double kappa = 0.0;
};

struct TrackingConfig {
  UkfParams ukf;
  // Process noise, as spectral densities (variance per second), so that Q scales with dt.
  double q_root_pos_m2ps = 1e-4;       // head position (eq. 20 is exact but for unmodelled jerk)
  double q_root_vel_m2ps3 = 4.0;       // head velocity random walk ((m/s^2)^2 s)
  double q_joint_pos_m2ps = 0.01;      // child joints: bone stretch and model error
  double q_joint_rate_rad2ps3 = 30.0;  // theta (bone angular rate) random walk
  // Measurement noise: isotropic joint jitter plus the Kinect v1 depth model on z
  // (sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2 / m^2, Nguyen et al. 2012).
  double meas_sd_m = 0.01;
  bool depth_noise_model = true;
  double min_confidence = 0.5;  // joints below it are left out of the update
  // Initial uncertainty of a freshly (re)initialised state.
  double init_pos_sd_m = 0.05;
  double init_unseen_pos_sd_m = 0.5;  // joints unseen at initialisation start at their parent
  double init_vel_sd_mps = 1.0;
  double init_rate_sd_radps = 3.0;
  // Per-joint Mahalanobis gate (chi-square, 3 dof): 16.27 = 99.9 %.
  double gate_chi2 = 16.27;
  int gate_reacquire_frames = 5;  // a joint rejected this many frames in a row is re-initialised
  // Person handling.
  double lost_timeout_s = 1.0;       // no detection for this long -> not tracked, re-init on return
  double max_predict_ahead_s = 0.5;  // predictions further ahead are clamped
  double max_step_s = 0.2;           // a gap longer than this is bridged in steps of this size
  // Divergence: mean normalised innovation (per measured scalar) above this for
  // divergence_frames consecutive updates, or any position sd above max_pos_sd_m -> re-init.
  double divergence_nis = 25.0;
  int divergence_frames = 10;
  double max_pos_sd_m = 2.0;
  // SPD repair: jitter added to the diagonal when a Cholesky factorisation fails.
  double spd_jitter = 1e-9;
};

}  // namespace aca
