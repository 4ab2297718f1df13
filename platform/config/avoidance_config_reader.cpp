#include "platform/config/avoidance_config_reader.hpp"

namespace aca::config {
namespace {

// Ranges are sanity limits; the defaults and their reasons are in docs/avoidance.md.
void read_rules(Section& s, const SafetyParams& params, RuleTableConfig& r) {
  s.doc(
       "Case 1 (\"fast\") is entered above v_h_danger + fast_on_margin and left below v_h_danger - "
       "speed_band")
      .real("speed_band_mps", r.speed_band_mps, 0.0, 1.0);
  s.doc("case 1 (fast) is entered above v_h_danger_mps plus this margin")
      .real("fast_on_margin_mps", r.fast_on_margin_mps, 0.0, 1.0);
  s.doc(
       "\"Static human\" (case 3): the fastest joint slower than this (on), faster than +band "
       "(off)")
      .real("static_speed_mps", r.static_speed_mps, 0.0, 1.0);
  s.doc(
       "hysteresis of the static test: a static person is released above static_speed_mps plus "
       "this")
      .real("static_band_mps", r.static_band_mps, 0.0, 1.0);
  s.doc("\"Approaching\" (case 2 needs it): approach speed above this")
      .real("approaching_mps", r.approaching_mps, 0.0, 1.0);
  s.doc(
       "the rule table's protective distance: avoidance is active inside D_obs = d_obs_m (S_p is the guard's)")
      .real("d_obs_m", r.d_obs_m, 0.05, 3.0);
  s.doc("hysteresis of the near test: avoidance ends only beyond D_obs plus this")
      .real("distance_band_m", r.distance_band_m, 0.0, 1.0);
  s.doc(
       "The human \"impedes the path\" when the path ahead (swept by the flange capsule) passes "
       "closer than this to a body cylinder")
      .real("impede_distance_m", r.impede_distance_m, 0.0, 2.0);
  s.doc(
       "Minimum time in an action before a switch to a LESS protective action (more protective "
       "ones are taken at once: case 2/3 -> case 1, anything -> STOP)")
      .real("min_dwell_s", r.min_dwell_s, 0.0, 10.0);
  s.doc("re-entering an action the episode already left waits this long (no chattering)")
      .real("reentry_dwell_s", r.reentry_dwell_s, 0.0, 60.0);
  if (r.speed_band_mps >= params.v_h_danger_mps)
    s.error_at("speed_band_mps", "must be below safety.v_h_danger_mps (case 1 could never end)");
  if (r.d_obs_m <= params.d_hr_min_m)
    s.error_at("d_obs_m", "must exceed safety.d_hr_min_m (avoidance would start inside it)");
}

// cycle_s, stop_decel_radps2 and dropout_gap_s are derived (safety_config()): no keys.
void read_separation(Section& s, SeparationConfig& c) {
  s.doc("T_r sensing part: capture to the frame being available, with 3 sigma of its jitter")
      .real("sensor_latency_s", c.sensor_latency_s, 0.0, 2.0);
  s.doc("T_r perception part beyond sensor_latency_s: frame available to its result in the loop")
      .real("perception_s", c.perception_s, 0.0, 1.0);
  s.doc("T_r: control cycles from a result's arrival to the set-point that reacts to it")
      .integer_as("reaction_cycles", c.reaction_cycles, 1, 10);
  s.doc("T_r: the set-points' time on the CAN bus (RPDOs + SYNC)").real("bus_s", c.bus_s, 0.0, 0.1);
  s.doc(
       "v_h of untracked people, new tracks, dropouts and inconsistent tracks (ISO 13855: never "
       "below 1.6)")
      .real("human_speed_mps", c.human_speed_mps, 1.6, 10.0);
  s.doc(
       "v_h of a confirmed, consistent track: estimated speed towards the arm plus this many sigma")
      .real("velocity_sigma_k", c.velocity_sigma_k, 0.0, 10.0);
  s.doc("consecutive fused frames before a track's speed estimate is trusted")
      .integer_as("confirm_frames", c.confirm_frames, 1, 100);
  s.doc("a track whose last update's mean normalised innovation exceeds this is inconsistent")
      .real("max_nis_per_dof", c.max_nis_per_dof, 0.1, 1000.0);
  s.doc("C: body parts the cylinders do not cover (fingers, hair)")
      .real("intrusion_c_m", c.intrusion_c_m, 0.0, 1.0);
  s.doc("Z_d = z_d_sigma * the tracked joint's position sigma ...")
      .real("z_d_sigma", c.z_d_sigma, 0.0, 10.0);
  s.doc("... but at least the Kinect depth noise at 2-3 m")
      .real("z_d_min_m", c.z_d_min_m, 0.0, 1.0);
  s.doc("Z_r: encoder + model (D-H, capsule) uncertainty").real("z_r_m", c.z_r_m, 0.0, 1.0);
}

void read_speed_filter(Section& s, SpeedFilterConfig& c) {
  s.doc("first-order low-pass of every joint velocity")
      .real("time_constant_s", c.time_constant_s, 0.0, 2.0);
  s.doc("soft-minimum length over the bones' distances").real("blend_m", c.blend_m, 0.0, 1.0);
}

void read_apf(Section& s, const SafetyParams& params, const RuleTableConfig& rules, ApfConfig& a) {
  s.doc("EE position error -> EE velocity")
      .real("attract_gain_per_s", a.attract_gain_per_s, 0.0, 100.0);
  s.doc("EE orientation error -> angular velocity")
      .real("orient_gain_per_s", a.orient_gain_per_s, 0.0, 100.0);
  s.doc("of the orientation rows in the EE least squares")
      .real("orientation_weight", a.orientation_weight, 0.0, 1.0);
  s.doc("DLS damping (rad/s per m/s scale)").real("damping", a.damping, 1e-4, 1.0);
  s.doc("range of the APF repulsion (eq. 22): repulsion acts below this distance")
      .real("d_obs_m", a.d_obs_m, 0.05, 3.0);
  s.doc("the constraint's floor: D_HR_min + 0.1 m margin").real("d_safe_m", a.d_safe_m, 0.05, 3.0);
  s.doc("repulsive speed of a control point at d_safe")
      .real("repulse_max_mps", a.repulse_max_mps, 0.0, 5.0);
  s.doc("eq. 22 as a velocity damper: approach <= k (d - d_safe)")
      .real("damper_gain_per_s", a.damper_gain_per_s, 0.0, 100.0);
  s.doc("case 2: reach over this horizon ").real("sphere_horizon_s", a.sphere_horizon_s, 0.0, 5.0);
  s.doc("... at least at v_h_danger (the case's upper bound)")
      .real("sphere_min_speed_mps", a.sphere_min_speed_mps, 0.0, 5.0);
  s.doc("RETURN: EE speed cap on the way back (path cruise) ")
      .real("return_speed_mps", a.return_speed_mps, 0.01, 5.0);
  s.doc("... and its gain to the held path point (0.3 m in 0.6 s)")
      .real("return_gain_per_s", a.return_gain_per_s, 0.0, 100.0);
  s.doc("KEEP_AWAY: extra retreat per metre inside d_safe")
      .real("keep_away_gain_per_s", a.keep_away_gain_per_s, 0.0, 100.0);
  s.doc("local minimum: the window over which the flange's progress to the target is measured")
      .real("lm_window_s", a.lm_window_s, 0.01, 10.0);
  s.doc("local minimum: the flange got no closer than this to the target in lm_window_s")
      .real("lm_progress_m", a.lm_progress_m, 0.0, 1.0);
  s.doc("local minimum: only while the target is farther than this")
      .real("goal_tolerance_m", a.goal_tolerance_m, 0.0, 1.0);
  s.doc("local minimum: speed of the tangential escape")
      .real("tangential_speed_mps", a.tangential_speed_mps, 0.0, 5.0);
  s.doc("local minimum: duration of the tangential escape").real("escape_s", a.escape_s, 0.0, 10.0);
  s.doc("still stuck after this long escaping: every direction is blocked (STOP)")
      .real("blocked_after_s", a.blocked_after_s, 0.0, 60.0);
  s.doc(
       "STOP is released once the probe's feasible flange velocity towards the target exceeds this")
      .real("stop_release_progress_mps", a.stop_release_progress_mps, 0.0, 5.0);
  s.doc("residual of the projection that counts as infeasible")
      .real("constraint_tolerance_mps", a.constraint_tolerance_mps, 0.0, 5.0);
  s.doc("sweeps of the velocity projection onto the obstacle constraints")
      .integer_as("projection_sweeps", a.projection_sweeps, 1, 100);
  if (a.d_safe_m >= a.d_obs_m) s.error_at("d_safe_m", "must be below planning.apf.d_obs_m");
  // One protective distance: the repulsion must reach as far as the avoidance the rules start.
  if (a.d_obs_m < rules.d_obs_m) {
    s.error_at("d_obs_m",
               "must not be below safety.rules.d_obs_m (the avoidance the rule table "
               "starts would have no repulsion)");
  }
  if (a.d_safe_m < params.d_hr_min_m) s.error_at("d_safe_m", "must not be below safety.d_hr_min_m");
}

void read_flacco(Section& s, FlaccoConfig& f) {
  s.doc("Repulsive magnitude V_max / (1 + exp((|D| 2 / rho - 1) alpha)) (Flacco et al. 2012)")
      .real("v_max_mps", f.v_max_mps, 0.0, 5.0);
  s.doc("distance scale rho of the repulsive magnitude V_max / (1 + exp((2 |D| / rho - 1) alpha))")
      .real("rho_m", f.rho_m, 0.01, 3.0);
  s.doc("steepness alpha of the repulsive magnitude's sigmoid").real("alpha", f.alpha, 0.1, 100.0);
  s.doc("EE position error -> EE velocity")
      .real("attract_gain_per_s", f.attract_gain_per_s, 0.0, 100.0);
  s.doc("EE orientation error -> angular velocity")
      .real("orient_gain_per_s", f.orient_gain_per_s, 0.0, 100.0);
  s.doc("DLS damping (rad/s per m/s scale)").real("damping", f.damping, 1e-4, 1.0);
  s.doc(
       "Repulsion counts as \"active\" above this fraction of v_max (off below half of it): each "
       "activation is one re-planning for Table 2's avoidance number")
      .real("active_fraction", f.active_fraction, 0.0, 1.0);
  s.doc("The obstacle-velocity term (docs/avoidance.md, section 4)")
      .real("obstacle_velocity_gain", f.obstacle_velocity_gain, 0.0, 10.0);
}

}  // namespace

void read_safety_tuning(Section& safety, const SafetyParams& params, RuleTableConfig& rules,
                        SeparationConfig& separation, SpeedFilterConfig& speed_filter) {
  Section r = safety.sub("rules");
  read_rules(r, params, rules);
  r.finish();
  Section sep = safety.sub("separation");
  read_separation(sep, separation);
  sep.finish();
  Section f = safety.sub("speed_filter");
  read_speed_filter(f, speed_filter);
  f.finish();
}

void read_planning_config(Section& planning, const SafetyParams& params,
                          const RuleTableConfig& rules, PlanningConfig& out) {
  Section apf = planning.sub("apf");
  read_apf(apf, params, rules, out.apf);
  apf.finish();
  Section flacco = planning.sub("flacco");
  read_flacco(flacco, out.flacco);
  flacco.finish();
  planning.doc("RETURN ends when the flange is this close to the old path")
      .real("on_path_tolerance_m", out.on_path_tolerance_m, 1e-4, 0.5);
}

}  // namespace aca::config
