#include "platform/config/robot_config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace aca::config {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A joint vector stored in the file in display units (value * to_si = SI).
void joints(Section& s, std::string_view key, JointVector& out, double to_si, double min,
            double max) {
  double v[kArmJoints];
  for (int j = 0; j < kArmJoints; ++j) v[j] = out(j) / to_si;
  s.reals(key, v, kArmJoints, min, max);
  for (int j = 0; j < kArmJoints; ++j) out(j) = v[j] * to_si;
}

void read_dh(Section& s, DhTable& dh) {
  JointVector a, alpha, d, offset;
  for (int j = 0; j < kArmJoints; ++j) {
    const DhRow& row = dh[static_cast<std::size_t>(j)];
    a(j) = row.a_m;
    alpha(j) = row.alpha_rad;
    d(j) = row.d_m;
    offset(j) = row.theta_offset_rad;
  }
  joints(s.doc("D-H link length a of each joint"), "a_m", a, 1.0, -5.0, 5.0);
  joints(s.doc("D-H link twist alpha of each joint"), "alpha_deg", alpha, kDeg, -360.0, 360.0);
  joints(s.doc("D-H link offset d of each joint"), "d_m", d, 1.0, -5.0, 5.0);
  joints(s.doc("D-H joint angle offset of each joint"), "theta_offset_deg", offset, kDeg, -360.0,
         360.0);
  for (int j = 0; j < kArmJoints; ++j)
    dh[static_cast<std::size_t>(j)] = {a(j), alpha(j), d(j), offset(j)};
  s.finish();
}

void read_limits(Section& s, JointLimits& l) {
  joints(s.doc("lower position limit of each joint"), "q_min_deg", l.q_min_rad, kDeg, -720.0,
         720.0);
  joints(s.doc("upper position limit of each joint"), "q_max_deg", l.q_max_rad, kDeg, -720.0,
         720.0);
  joints(s.doc("speed limit of each joint"), "qd_max_degps", l.qd_max_radps, kDeg, 1.0, 2000.0);
  joints(s.doc("acceleration limit of each joint"), "qdd_max_degps2", l.qdd_max_radps2, kDeg, 1.0,
         20000.0);
  for (int j = 0; j < kArmJoints; ++j) {
    if (l.q_min_rad(j) >= l.q_max_rad(j)) {
      s.error_at(s.has("q_max_deg") ? "q_max_deg" : "q_min_deg",
                 "joint " + std::to_string(j + 1) + ": q_min_deg must be below q_max_deg");
      break;
    }
  }
  s.finish();
}

void read_ik(Section& s, IkParams& p) {
  s.doc("CLIK feedback gain on the position error")
      .real("position_gain_per_s", p.position_gain_per_s, 0.1, 1000.0);
  s.doc("... and on the orientation error")
      .real("orientation_gain_per_s", p.orientation_gain_per_s, 0.1, 1000.0);
  s.doc("lambda_max of the damped least squares").real("damping_max", p.damping_max, 1e-4, 1.0);
  s.doc("sigma_min below which damping starts")
      .real("singular_threshold", p.singular_threshold, 1e-4, 1.0);
  double margin_deg = p.joint_limit_margin_rad / kDeg;
  s.doc("the planner keeps the joints this far inside their position limits")
      .real("joint_limit_margin_deg", margin_deg, 0.0, 10.0);
  p.joint_limit_margin_rad = margin_deg * kDeg;
  s.doc("Iterative solve (path set-up, tests): Newton-like steps of at most max_step_rad per joint")
      .integer_as("solve_max_iterations", p.solve_max_iterations, 1, 10000);
  double step_deg = p.solve_max_step_rad / kDeg;
  s.doc("iterative IK (path set-up): largest step per joint per iteration")
      .real("solve_max_step_deg", step_deg, 0.1, 90.0);
  p.solve_max_step_rad = step_deg * kDeg;
  s.doc("iterative IK: position tolerance")
      .real("solve_tolerance_m", p.solve_tolerance_m, 1e-9, 1e-2);
  double tol_deg = p.solve_tolerance_rad / kDeg;
  s.doc("iterative IK: orientation tolerance").real("solve_tolerance_deg", tol_deg, 1e-7, 1.0);
  p.solve_tolerance_rad = tol_deg * kDeg;
  s.finish();
}

// [[robot.capsule]]: when present, the tables replace the default set.
void read_capsules(Section& robot, CapsuleSet& set) {
  if (!robot.has("capsule") && !robot.describing()) return;
  CapsuleSet read;
  read.count = 0;
  robot.each("capsule", [&](Section& c) {
    if (read.count >= kMaxArmCapsules) {
      if (read.count == kMaxArmCapsules) {
        c.error_here("at most " + std::to_string(kMaxArmCapsules) + " capsules");
      }
      ++read.count;
      return;
    }
    CapsuleSpec& spec = read.capsules[static_cast<std::size_t>(read.count++)];
    c.doc("link the capsule is fixed to (for point_jacobian)")
        .integer_as("link", spec.link, 0, kArmJoints, true);
    c.doc("first end of the capsule's axis, in the link's frame")
        .vec3("a_m", spec.a_link_m, -3.0, 3.0, true);
    c.doc("second end of the capsule's axis, in the link's frame")
        .vec3("b_m", spec.b_link_m, -3.0, 3.0, true);
    c.doc("capsule radius (it must contain the link's envelope)")
        .real("radius_m", spec.radius_m, 0.005, 0.5, true);
  });
  if (read.count > kMaxArmCapsules) read.count = kMaxArmCapsules;
  set = read;
}

// R = Rz(yaw) Ry(pitch) Rx(roll), as for the camera mount.
void rotation(Section& s, std::string_view key, Eigen::Quaterniond& r) {
  if (!s.has(key) && !s.describing()) return;
  double rpy[3] = {0.0, 0.0, 0.0};
  s.reals(key, rpy, 3, -360.0, 360.0);
  r = Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX());
}

void check_segments(Section& path, const PathConfig& p) {
  for (int i = 0; i < p.count; ++i) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>((i + 1) % p.count);
    if ((p.p_base_m[b] - p.p_base_m[a]).norm() < 0.01) {
      path.error_at("waypoint", "waypoints " + std::to_string(i) + " and " +
                                    std::to_string((i + 1) % p.count) + " are closer than 1 cm");
      return;
    }
  }
}

void read_path(Section& s, PathConfig& p) {
  s.doc("EE cruise speed along a segment").real("speed_mps", p.speed_mps, 0.01, 2.0);
  s.doc("EE acceleration / deceleration").real("accel_mps2", p.accel_mps2, 0.01, 20.0);
  double w_degps = p.angular_speed_radps / kDeg, dw_degps2 = p.angular_accel_radps2 / kDeg;
  s.doc("flange cruise angular speed along a segment")
      .real("angular_speed_degps", w_degps, 1.0, 720.0);
  s.doc("flange angular acceleration and deceleration")
      .real("angular_accel_degps2", dw_degps2, 1.0, 7200.0);
  p.angular_speed_radps = w_degps * kDeg;
  p.angular_accel_radps2 = dw_degps2 * kDeg;
  s.doc("standstill at every waypoint").real("dwell_s", p.dwell_s, 0.0, 60.0);
  Eigen::Quaterniond common = p.r_base[0];
  const bool has_common = s.has("rpy_deg");
  rotation(s.doc("flange orientation (roll, pitch, yaw) at every waypoint that gives none"),
           "rpy_deg", common);
  if (s.has("waypoint") || s.describing()) {
    PathConfig read = p;
    read.count = 0;
    s.each("waypoint", [&](Section& w) {
      const int i = read.count++;
      if (i >= kMaxPathWaypoints) {
        if (i == kMaxPathWaypoints)
          w.error_here("at most " + std::to_string(kMaxPathWaypoints) + " waypoints");
        return;
      }
      w.doc("waypoint position in the robot base frame")
          .vec3("p_base_m", read.p_base_m[static_cast<std::size_t>(i)], -3.0, 3.0, true);
      read.r_base[static_cast<std::size_t>(i)] = common;
      rotation(w.doc("flange orientation (roll, pitch, yaw) at this waypoint"), "rpy_deg",
               read.r_base[static_cast<std::size_t>(i)]);
    });
    if (read.count < 2) s.error_at("waypoint", "the path needs at least 2 waypoints");
    read.count = std::min(read.count, kMaxPathWaypoints);
    p = read;
  } else if (has_common) {
    for (auto& r : p.r_base) r = common;
  }
  if (p.count >= 2) check_segments(s, p);
  s.finish();
}

}  // namespace

void read_robot_config(Section& section, RobotConfig& out) {
  joints(section.doc("joint angles the arm boots at and returns to"), "home_deg", out.home_q_rad,
         kDeg, -720.0, 720.0);
  Section dh = section.sub("dh");
  read_dh(dh, out.dh);
  Section limits = section.sub("limits");
  read_limits(limits, out.limits);
  Section ik = section.sub("ik");
  read_ik(ik, out.ik);
  read_capsules(section, out.capsules);
  Section path = section.sub("path");
  read_path(path, out.path);
  const JointLimits& l = out.limits;
  for (int j = 0; j < kArmJoints; ++j) {
    if (out.home_q_rad(j) < l.q_min_rad(j) || out.home_q_rad(j) > l.q_max_rad(j)) {
      section.error_at("home_deg", "joint " + std::to_string(j + 1) + " is outside its limits");
      break;
    }
  }
}

}  // namespace aca::config
