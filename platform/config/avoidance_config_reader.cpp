#include "platform/config/avoidance_config_reader.hpp"

namespace aca::config {
namespace {

// Ranges are sanity limits; the defaults and their reasons are in docs/avoidance.md.
void read_rules(Section& s, const SafetyParams& params, RuleTableConfig& r) {
  s.real("speed_band_mps", r.speed_band_mps, 0.0, 1.0);
  s.real("fast_on_margin_mps", r.fast_on_margin_mps, 0.0, 1.0);
  s.real("static_speed_mps", r.static_speed_mps, 0.0, 1.0);
  s.real("static_band_mps", r.static_band_mps, 0.0, 1.0);
  s.real("approaching_mps", r.approaching_mps, 0.0, 1.0);
  s.real("d_obs_m", r.d_obs_m, 0.05, 3.0);
  s.real("distance_band_m", r.distance_band_m, 0.0, 1.0);
  s.real("impede_distance_m", r.impede_distance_m, 0.0, 2.0);
  s.real("min_dwell_s", r.min_dwell_s, 0.0, 10.0);
  s.real("reentry_dwell_s", r.reentry_dwell_s, 0.0, 60.0);
  if (r.speed_band_mps >= params.v_h_danger_mps)
    s.error_at("speed_band_mps", "must be below safety.v_h_danger_mps (case 1 could never end)");
  if (r.d_obs_m <= params.d_hr_min_m)
    s.error_at("d_obs_m", "must exceed safety.d_hr_min_m (avoidance would start inside it)");
}

// cycle_s, stop_decel_radps2 and dropout_gap_s are derived (safety_config()): no keys.
void read_separation(Section& s, SeparationConfig& c) {
  s.real("sensor_latency_s", c.sensor_latency_s, 0.0, 2.0);
  s.real("perception_s", c.perception_s, 0.0, 1.0);
  s.integer_as("reaction_cycles", c.reaction_cycles, 1, 10);
  s.real("bus_s", c.bus_s, 0.0, 0.1);
  s.real("human_speed_mps", c.human_speed_mps, 1.6, 10.0);  // never below ISO 13855's
  s.real("velocity_sigma_k", c.velocity_sigma_k, 0.0, 10.0);
  s.integer_as("confirm_frames", c.confirm_frames, 1, 100);
  s.real("max_nis_per_dof", c.max_nis_per_dof, 0.1, 1000.0);
  s.real("intrusion_c_m", c.intrusion_c_m, 0.0, 1.0);
  s.real("z_d_sigma", c.z_d_sigma, 0.0, 10.0);
  s.real("z_d_min_m", c.z_d_min_m, 0.0, 1.0);
  s.real("z_r_m", c.z_r_m, 0.0, 1.0);
}

void read_speed_filter(Section& s, SpeedFilterConfig& c) {
  s.real("time_constant_s", c.time_constant_s, 0.0, 2.0);
  s.real("blend_m", c.blend_m, 0.0, 1.0);
}

void read_apf(Section& s, const SafetyParams& params, ApfConfig& a) {
  s.real("attract_gain_per_s", a.attract_gain_per_s, 0.0, 100.0);
  s.real("orient_gain_per_s", a.orient_gain_per_s, 0.0, 100.0);
  s.real("orientation_weight", a.orientation_weight, 0.0, 1.0);
  s.real("damping", a.damping, 1e-4, 1.0);
  s.real("d_obs_m", a.d_obs_m, 0.05, 3.0);
  s.real("d_safe_m", a.d_safe_m, 0.05, 3.0);
  s.real("repulse_max_mps", a.repulse_max_mps, 0.0, 5.0);
  s.real("damper_gain_per_s", a.damper_gain_per_s, 0.0, 100.0);
  s.real("sphere_horizon_s", a.sphere_horizon_s, 0.0, 5.0);
  s.real("sphere_min_speed_mps", a.sphere_min_speed_mps, 0.0, 5.0);
  s.real("return_speed_mps", a.return_speed_mps, 0.01, 5.0);
  s.real("return_gain_per_s", a.return_gain_per_s, 0.0, 100.0);
  s.real("keep_away_gain_per_s", a.keep_away_gain_per_s, 0.0, 100.0);
  s.real("lm_window_s", a.lm_window_s, 0.01, 10.0);
  s.real("lm_progress_m", a.lm_progress_m, 0.0, 1.0);
  s.real("goal_tolerance_m", a.goal_tolerance_m, 0.0, 1.0);
  s.real("tangential_speed_mps", a.tangential_speed_mps, 0.0, 5.0);
  s.real("escape_s", a.escape_s, 0.0, 10.0);
  s.real("blocked_after_s", a.blocked_after_s, 0.0, 60.0);
  s.real("stop_release_progress_mps", a.stop_release_progress_mps, 0.0, 5.0);
  s.real("constraint_tolerance_mps", a.constraint_tolerance_mps, 0.0, 5.0);
  s.integer_as("projection_sweeps", a.projection_sweeps, 1, 100);
  if (a.d_safe_m >= a.d_obs_m) s.error_at("d_safe_m", "must be below planning.apf.d_obs_m");
  if (a.d_safe_m < params.d_hr_min_m) s.error_at("d_safe_m", "must not be below safety.d_hr_min_m");
}

void read_flacco(Section& s, FlaccoConfig& f) {
  s.real("v_max_mps", f.v_max_mps, 0.0, 5.0);
  s.real("rho_m", f.rho_m, 0.01, 3.0);
  s.real("alpha", f.alpha, 0.1, 100.0);
  s.real("attract_gain_per_s", f.attract_gain_per_s, 0.0, 100.0);
  s.real("orient_gain_per_s", f.orient_gain_per_s, 0.0, 100.0);
  s.real("damping", f.damping, 1e-4, 1.0);
  s.real("active_fraction", f.active_fraction, 0.0, 1.0);
  s.real("obstacle_velocity_gain", f.obstacle_velocity_gain, 0.0, 10.0);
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

void read_planning_config(Section& planning, const SafetyParams& params, PlanningConfig& out) {
  Section apf = planning.sub("apf");
  read_apf(apf, params, out.apf);
  apf.finish();
  Section flacco = planning.sub("flacco");
  read_flacco(flacco, out.flacco);
  flacco.finish();
  planning.real("on_path_tolerance_m", out.on_path_tolerance_m, 1e-4, 0.5);
}

}  // namespace aca::config
