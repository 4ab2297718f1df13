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
  // Defaults: coordinate search over all recordings of shared/data (docs/tracking.md, Accuracy).
  double q_root_pos_m2ps = 5e-5;      // hip centre position (eq. 20 is exact but for jerk)
  double q_root_vel_m2ps3 = 2.5;      // hip centre velocity random walk ((m/s^2)^2 s)
  double q_joint_pos_m2ps = 1e-4;     // torso joints: bone stretch and model error
  double q_joint_rate_rad2ps3 = 5.0;  // theta (bone angular rate) random walk
  // Limb joints (elbows, wrists, knees, feet: SkeletonModel::is_limb) swing faster and turn more
  // abruptly than the torso, and Kinect/NITE measure them worse (CAD-60).
  double q_limb_pos_m2ps = 1.6e-3;  // real skeletons stretch limb bones (SDK feet: cm)
  double q_limb_rate_rad2ps3 = 150.0;
  // Measurement noise: isotropic joint jitter plus the Kinect v1 depth model on z
  // (sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2 / m^2, Nguyen et al. 2012).
  double meas_sd_m = 0.008;       // torso and head (initial value when adapted)
  double meas_sd_limb_m = 0.011;  // limb joints
  // Adaptive joint jitter (Sage-Husa): each joint's lateral variance follows the exponential mean,
  // over meas_adapt_s, of its innovation variance minus the predicted variance, clamped to
  // [meas_sd_min_m, meas_sd_max_m]. Sensors differ (NITE smooths to 1-4 mm, the SDK jitters by
  // cm); 0 keeps R fixed at the values above.
  double meas_adapt_s = 0.0;
  double meas_sd_min_m = 0.002;
  double meas_sd_max_m = 0.05;
  bool depth_noise_model = true;
  double min_confidence = 0.5;  // joints below it are left out of the update
  // Initial uncertainty of a freshly (re)initialised state.
  double init_pos_sd_m = 0.05;
  double init_unseen_pos_sd_m = 0.5;  // joints unseen at initialisation start at their parent
  double init_vel_sd_mps = 1.0;
  double init_rate_sd_radps = 3.0;
  // Per-joint Mahalanobis gate (chi-square, 3 dof). 16.27 (99.9 %) rejected real fast motion of
  // NITE/SDK skeletons (their errors are not Gaussian); 50 (about 7 sigma) passes it and still
  // rejects a 1 m jump (a looser 234 helped the recordings slightly but let a persistent 1 m jump
  // in, test PersistentJumpIsReacquired).
  double gate_chi2 = 50.0;
  int gate_reacquire_frames = 5;  // a joint rejected this many frames in a row is re-initialised
  // Person handling.
  double lost_timeout_s = 1.0;       // no detection for this long -> not tracked, re-init on return
  double max_predict_ahead_s = 0.5;  // predictions further ahead are clamped
  // Predictions assume v1 and theta decay as exp(-tau / predict_decay_s) (human motion reverses
  // within a few hundred ms; a constant rate overshoots at long horizons). 0: constant rates.
  double predict_decay_s = 0.1;
  double max_step_s = 0.2;
  // A fused measurement later than this after the one before is a dropout: the track's run of
  // consecutive updates restarts (the guard then assumes the ISO 13855 speed until the track is
  // confirmed again). 1.5 frame periods of the 30 Hz Kinect.
  double dropout_gap_s = 0.05;  // a gap longer than this is bridged in steps of this size
  // Divergence: mean normalised innovation (per measured scalar) above this for
  // divergence_frames consecutive updates, or any position sd above max_pos_sd_m -> re-init.
  double divergence_nis = 25.0;
  int divergence_frames = 10;
  double max_pos_sd_m = 2.0;
  // SPD repair: jitter added to the diagonal when a Cholesky factorisation fails.
  double spd_jitter = 1e-9;
};

}  // namespace aca
