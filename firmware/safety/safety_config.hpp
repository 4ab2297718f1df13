#pragma once
// Configuration of the safety module: the rule table's thresholds, hysteresis and dwell times,
// and the ISO/TS 15066 protective-separation constants. The paper's three numbers come from
// SafetyParams (firmware/common/safety_params.hpp); everything else here is an ASSUMPTION,
// documented in docs/avoidance.md. Read from [safety.rules], [safety.separation] and
// [safety.speed_filter] (platform/config).

#include "firmware/common/safety_params.hpp"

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
  // Avoidance is active inside the protective distance D_obs = max(d_obs_m, S_p); it is left
  // only when the separation exceeds D_obs + distance_band_m.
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

struct SeparationConfig {
  // ISO/TS 15066 S_p = S_h + S_r + S_s + C + Z_d + Z_r (docs/avoidance.md).
  double human_speed_mps = 1.6;          // ISO 13855 walking speed, used unless tracked speed
  bool use_tracked_human_speed = false;  // true: max(tracked approach speed, min_human_speed)
  double min_human_speed_mps = 0.3;      // floor for the tracked speed
  // Sensing part of T_r, capture to the loop: the Kinect's end-to-end latency plus 3 sigma of
  // its jitter plus perception (SDK skeleton 146 + 24 ms; depth stream 100 + 24 ms and at most a
  // 33 ms frame period of perception), docs/kinect_sim.md "Latency". Measure it on the box.
  double sensor_latency_s = 0.17;
  double cycle_s = 0.004;       // one control cycle of reaction: loop.period_ms (set at load)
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
