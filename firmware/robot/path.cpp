#include "firmware/robot/path.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/robot/pose_error.hpp"

namespace aca {

WorkingPath::WorkingPath(const PathConfig& config)
    : count_(config.count), dwell_s_(config.dwell_s) {
  for (int i = 0; i < count_; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const auto b = static_cast<std::size_t>((i + 1) % count_);
    Segment& seg = segments_[a];
    seg.p0 = config.p_base_m[a];
    const Eigen::Vector3d chord = config.p_base_m[b] - seg.p0;
    seg.length = chord.norm();
    seg.direction =
        seg.length > 0.0 ? Eigen::Vector3d(chord / seg.length) : Eigen::Vector3d::Zero();
    seg.s0 = length_m_;
    length_m_ += seg.length;
    seg.r0 = config.r_base[a].normalized();
    const Eigen::Vector3d turn = orientation_error(config.r_base[b].normalized(), seg.r0);
    const double angle = turn.norm();
    seg.turn_per_m =
        seg.length > 0.0 ? Eigen::Vector3d(turn / seg.length) : Eigen::Vector3d::Zero();
    // The angular limits bound s_dot through the turn per metre.
    seg.v_max = config.speed_mps;
    seg.a_max = config.accel_mps2;
    if (angle > 0.0) {
      seg.v_max = std::min(seg.v_max, config.angular_speed_radps * seg.length / angle);
      seg.a_max = std::min(seg.a_max, config.angular_accel_radps2 * seg.length / angle);
    }
  }
}

double WorkingPath::waypoint_progress(int i) const {
  return segments_[static_cast<std::size_t>(i % count_)].s0;
}

double WorkingPath::cycle_time_s() const {
  double t = 0.0;
  for (int i = 0; i < count_; ++i) {
    const Segment& seg = segments_[static_cast<std::size_t>(i)];
    const double v = seg.v_max * time_scale_, a = seg.a_max * time_scale_ * time_scale_;
    t += seg.length >= v * v / a ? seg.length / v + v / a : 2.0 * std::sqrt(seg.length / a);
    t += dwell_s_;
  }
  return t;
}

double WorkingPath::wrap(double s_m) const {
  double s = std::fmod(s_m, length_m_);
  if (s < 0.0) s += length_m_;
  return s;
}

int WorkingPath::segment_at(double s_m) const {
  int i = 0;
  while (i + 1 < count_ && s_m >= segments_[static_cast<std::size_t>(i + 1)].s0) ++i;
  return i;
}

PathSample WorkingPath::sample(double s_m) const {
  const double s = wrap(s_m);
  PathSample out;
  out.segment = segment_at(s);
  const Segment& seg = segments_[static_cast<std::size_t>(out.segment)];
  const double along = std::clamp(s - seg.s0, 0.0, seg.length);
  out.p_base_m = seg.p0 + along * seg.direction;
  const Eigen::Vector3d turn = along * seg.turn_per_m;
  const double angle = turn.norm();
  const Eigen::Quaterniond delta = angle > 0.0
                                       ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle))
                                       : Eigen::Quaterniond::Identity();
  out.r_base = delta * seg.r0;
  out.tangent_base = seg.direction;
  out.w_per_m_base = seg.turn_per_m;
  return out;
}

PoseTarget WorkingPath::target(const PathState& state) const {
  const PathSample p = sample(state.s_m);
  PoseTarget t;
  t.p_base_m = p.p_base_m;
  t.r_base = p.r_base;
  t.v_base_mps = p.tangent_base * state.s_dot_mps;
  t.w_base_radps = p.w_per_m_base * state.s_dot_mps;
  return t;
}

void WorkingPath::advance(PathState& state, double dt_s, double speed_scale,
                          double v_limit_mps) const {
  if (state.dwell_left_s > 0.0) {
    state.s_dot_mps = 0.0;
    state.dwell_left_s -= dt_s;
    if (state.dwell_left_s > 0.0) return;
    dt_s = -state.dwell_left_s;  // the rest of this step is spent moving
    state.dwell_left_s = 0.0;
  }
  state.s_m = wrap(state.s_m);
  const Segment& seg = segments_[static_cast<std::size_t>(segment_at(state.s_m))];
  const double remaining = seg.s0 + seg.length - state.s_m;
  const double a = seg.a_max * time_scale_ * time_scale_;
  const double v_cap =
      std::min(seg.v_max * time_scale_ * std::clamp(speed_scale, 0.0, 1.0), v_limit_mps);
  // The braking curve, evaluated where this step ends: v_new^2 = 2 a (remaining - ds) with
  // ds = (v + v_new) dt / 2, solved for v_new.
  const double v = state.s_dot_mps;
  const double disc = a * a * dt_s * dt_s - 4.0 * (a * dt_s * v - 2.0 * a * remaining);
  const double v_brake = 0.5 * (-a * dt_s + std::sqrt(std::max(0.0, disc)));
  const bool braking = v_brake < v_cap;
  const double v_target = std::min(v_cap, v_brake);
  // Below the profile: accelerate; above it (braking, or slowed by speed_scale): follow it down.
  const double v_new = v < v_target ? std::min(v + a * dt_s, v_target) : v_target;
  const double ds = 0.5 * (v + v_new) * dt_s;
  // Arrived: within one step of standstill on the braking curve (the last few micrometres are
  // snapped), or the step would pass the waypoint.
  if (ds >= remaining || (braking && v <= a * dt_s)) {
    state.s_m = wrap(seg.s0 + seg.length);
    state.s_dot_mps = 0.0;
    state.dwell_left_s = dwell_s_;
    return;
  }
  state.s_m += ds;
  state.s_dot_mps = v_new;
}

double WorkingPath::closest_progress(const Eigen::Vector3d& p_base) const {
  double best_s = 0.0, best_d2 = -1.0;
  for (int i = 0; i < count_; ++i) {
    const Segment& seg = segments_[static_cast<std::size_t>(i)];
    const double along = std::clamp((p_base - seg.p0).dot(seg.direction), 0.0, seg.length);
    const double d2 = (seg.p0 + along * seg.direction - p_base).squaredNorm();
    if (best_d2 < 0.0 || d2 < best_d2) {
      best_d2 = d2;
      best_s = seg.s0 + along;
    }
  }
  return wrap(best_s);
}

void WorkingPath::scale_time(double k) {
  time_scale_ *= std::clamp(k, 1e-3, 1.0);
}

}  // namespace aca
