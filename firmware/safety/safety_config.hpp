#pragma once
// Configuration of the safety module: the rule table's thresholds, hysteresis and dwell times,
// and the ISO/TS 15066 protective-separation constants. The paper's three numbers come from
// SafetyParams (firmware/common/safety_params.hpp); everything else here is an ASSUMPTION,
// documented in docs/avoidance.md. Read from [safety.rules], [safety.separation] and
// [safety.speed_filter] (platform/config).

#include "firmware/common/safety_params.hpp"
#include "firmware/robot/robot_config.hpp"

namespace aca {

struct RuleTableConfig {
  // Case 1 ("fast") is entered above v_h_danger + fast_on_margin and left below
  // v_h_danger - speed_band.
  double speed_band_mps = 0.03;
  double fast_on_margin_mps = 0.0;
  // "Static human" (case 3): the fastest joint slower than this (on), faster than +band (off).
  double static_speed_mps = 0.05;
  double static_band_mps = 0.02;
  // "Approaching" (case 2 needs it): approach speed above this.
  double approaching_mps = 0.02;
  // Avoidance is active inside D_obs = d_obs_m (the paper's 0.5 m); it is left only when the
  // separation exceeds D_obs + distance_band_m. ISO/TS 15066's S_p is the separation guard's,
  // which holds every step to it whatever the rule table asks (no wider zone here: widened to
  // S_p, about 1 m for a person moving near the arm, the expert kept away or bypassed wherever
  // the guard would only have slowed the arm).
  double d_obs_m = 0.5;
  double distance_band_m = 0.05;
  // The human "impedes the path" when the path ahead (swept by the flange capsule) passes
  // closer than this to a body cylinder.
  double impede_distance_m = 0.3;
  // Minimum time in an action before a switch to a LESS protective action (more protective
  // ones are taken at once: case 2/3 -> case 1, anything -> STOP).
  double min_dwell_s = 0.3;
  // Flip-flop: within one avoidance episode (until the arm is back to CONTINUE), a relaxing switch
  // back into an action the arm had relaxed into and escalated out of again waits reentry_dwell_s
  // instead (a standing person's noisy "static" reading otherwise flips case 3 -> 2 at once and
  // back after min_dwell_s, every second).
  double reentry_dwell_s = 10.0;
};

// ISO/TS 15066:2016 5.5.4 speed and separation monitoring: S_p = S_h + S_r + S_s + C + Z_d + Z_r
// (docs/avoidance.md maps each term to its clause and source). Read from [safety.separation];
// cycle_s, stop_decel_radps2 and dropout_gap_s are not keys of their own: safety_config()
// (firmware/control/config.hpp) derives them from loop.period_ms, the drives' quick-stop
// deceleration and tracking.dropout_gap_s, so the guard and what it models cannot disagree.
struct SeparationConfig {
  // --- T_r = sensor_latency_s + perception_s + reaction_cycles * cycle_s + bus_s ------------
  // Capture to the frame being available to the host, with 3 sigma of its jitter: the worse of
  // the two inputs, the Kinect SDK skeleton's 146 + 3 x 8 ms (Livingston et al. 2012); the depth
  // stream's 100 + 3 x 8 ms plus perception_s stays below it (docs/kinect_sim.md "Latency").
  // Measure it on the box.
  double sensor_latency_s = 0.17;
  // Frame available -> its result in the loop, beyond what sensor_latency_s holds (the SDK
  // skeleton's figure includes the SDK's own perception; the depth path's 3 ms staging and at
  // most one 33 ms frame fit in the 46 ms by which its latency is below the skeleton's).
  double perception_s = 0.0;
  // A result can arrive just after a cycle started: one cycle until it is read, one for each of
  // the first two parts of the filter step (ControlLoop::estimate_track_human spreads it over
  // three cycles); the third part's cycle computes and sends the set-point.
  int reaction_cycles = 3;
  double cycle_s = 0.004;  // derived: loop.period_ms
  // RPDOs + SYNC on the wire (7 frames of <= 135 bits at 1 Mbit/s: 0.95 ms), rounded up.
  double bus_s = 0.001;
  // --- T_s: the arm's stopping time at the drives' quick-stop deceleration ------------------
  // derived: drives.quick_stop_decel_radps2 (the value the drives brake at, the sim's too)
  JointVector stop_decel_radps2 = joint_vector(10.0, 10.0, 10.0, 20.0, 20.0, 30.0);
  // --- v_h: the human's speed towards the robot ---------------------------------------------
  // ISO 13855:2010 6.2.3 (K = 1600 mm/s, walking approach), which ISO/TS 15066 5.5.4.2 refers
  // to: people nobody tracks, a track's first frames, after a dropout, whenever inconsistent.
  double human_speed_mps = 1.6;
  // A confirmed, consistent track: each joint's estimated speed towards the arm plus k sigma
  // of it (the tracker's velocity covariance along that direction).
  double velocity_sigma_k = 3.0;
  int confirm_frames = 5;        // consecutive fused frames before the estimate counts
  double max_nis_per_dof = 9.0;  // last update's mean normalised innovation (3 sigma squared)
  double dropout_gap_s = 0.05;   // derived: tracking.dropout_gap_s (a track older than the
                                 // latency, perception and this is in a dropout)
  // --- C, Z_d, Z_r ---------------------------------------------------------------------------
  double intrusion_c_m = 0.05;  // C: body parts the cylinders do not cover (fingers, hair)
  double z_d_sigma = 3.0;       // Z_d = z_d_sigma * tracked joint position sigma ...
  double z_d_min_m = 0.02;      // ... but at least the Kinect depth noise at 2-3 m
  double z_r_m = 0.01;          // Z_r: encoder + model (D-H, capsule) uncertainty
};

// The rule table's speed signals (firmware/safety/approach_speed.hpp): the tracked joint
// velocities low-passed, the approach component blended over the bones near the arm.
struct SpeedFilterConfig {
  double time_constant_s = 0.15;  // first-order low-pass of every joint velocity
  double blend_m = 0.05;          // soft-minimum length over the bones' distances
};

struct SafetyConfig {
  SafetyParams params;
  RuleTableConfig rules;
  SeparationConfig separation;
  SpeedFilterConfig speed_filter;
};

}  // namespace aca
