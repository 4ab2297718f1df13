#pragma once
// Configuration of the arm model (D-H table, limits, link capsules, IK gains, working path).
// Owned by the robot module; filled in by platform/config/robot_config_reader.cpp.
//
// Only the D-H table is public (Du et al. 2018, table 1). Every other default below is an
// ASSUMPTION about the GOOGOL GRB3016 (a 6-axis arm of ~1.2 m reach), chosen to be plausible for
// an arm of that size and written down in docs/robot.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/arm.hpp"

namespace aca {

inline constexpr int kMaxArmCapsules = 8;
inline constexpr int kMaxPathWaypoints = 16;

inline JointVector joint_vector(double q1, double q2, double q3, double q4, double q5, double q6) {
  JointVector q;
  q << q1, q2, q3, q4, q5, q6;
  return q;
}

inline constexpr double deg_to_rad(double deg) {
  return deg * 3.14159265358979323846 / 180.0;
}

// One row of a standard (distal) D-H table: T = Rz(q + theta_offset) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double a_m;
  double alpha_rad;
  double d_m;
  double theta_offset_rad;
};

using DhTable = std::array<DhRow, kArmJoints>;

// Du et al. 2018, table 1 (mm -> m).
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr DhTable kGrb3016Dh{{
    {0.150, -kPi / 2, 0.250, 0.0},
    {0.570, -kPi, 0.000, -kPi / 2},
    {0.150, kPi / 2, 0.000, 0.0},
    {0.000, -kPi / 2, 0.650, 0.0},
    {0.000, -kPi / 2, 0.000, -kPi / 2},
    {0.000, 0.0, -0.200, 0.0},
}};

// ASSUMPTION: limits of a typical 1.2 m, ~16 kg payload six-axis arm (not published for the
// GRB3016). Angles are D-H joint variables q (the table's offsets are added on top).
struct JointLimits {
  JointVector q_min_rad = joint_vector(deg_to_rad(-170), deg_to_rad(-80), deg_to_rad(-70),
                                       deg_to_rad(-180), deg_to_rad(-35), deg_to_rad(-270));
  JointVector q_max_rad = joint_vector(deg_to_rad(170), deg_to_rad(140), deg_to_rad(170),
                                       deg_to_rad(180), deg_to_rad(215), deg_to_rad(270));
  JointVector qd_max_radps = joint_vector(3.0, 2.8, 3.0, 5.5, 5.5, 7.5);
  JointVector qdd_max_radps2 = joint_vector(10.0, 10.0, 10.0, 20.0, 20.0, 30.0);
};

// A capsule fixed to one link: segment endpoints in that link's D-H frame (frame i moves with
// joint i; link 0 is the fixed base).
struct CapsuleSpec {
  int link = 0;
  Eigen::Vector3d a_link_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_link_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

// ASSUMPTION: radii of the GRB3016's links (not published); endpoints follow the D-H geometry.
struct CapsuleSet {
  int count = 6;
  std::array<CapsuleSpec, kMaxArmCapsules> capsules{{
      // Rotating column, base floor to shoulder height (frame 1: y1 = -z0).
      {1, {-0.150, 0.250, 0.0}, {-0.150, 0.0, 0.0}, 0.09},
      // Shoulder offset a1 to the joint-2 axis.
      {1, {-0.150, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.09},
      // Upper arm a2 (frame 2: the link runs along -x2 back to joint 2).
      {2, {-0.570, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.08},
      // Elbow offset a3.
      {3, {-0.150, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.08},
      // Forearm d4 to the wrist centre.
      {3, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.650}, 0.07},
      // Wrist and tool: wrist centre (d6 = -0.2 m back along z6) to 5 cm past the flange.
      {6, {0.0, 0.0, 0.200}, {0.0, 0.0, -0.050}, 0.06},
      {},
      {},
  }};
};

// Closed-loop IK (firmware/robot/ik.hpp).
struct IkParams {
  double position_gain_per_s = 40.0;                // CLIK feedback gain on the position error
  double orientation_gain_per_s = 40.0;             // ... and on the orientation error
  double damping_max = 0.04;                        // lambda_max of the damped least squares
  double singular_threshold = 0.04;                 // sigma_min below which damping starts
  double joint_limit_margin_rad = deg_to_rad(1.0);  // keep this far inside the position limits
  // Iterative solve (path set-up, tests): Newton-like steps of at most max_step_rad per joint.
  int solve_max_iterations = 100;
  double solve_max_step_rad = 0.3;
  double solve_tolerance_m = 1e-6;
  double solve_tolerance_rad = 1e-5;
};

// The working path: a closed polygon through the waypoints (EE flange positions in the base
// frame); the arm stops at every waypoint (pick-and-place), dwells, and moves on.
struct PathConfig {
  int count = 4;
  // ASSUMPTION: a pick-and-place loop in front of the robot, 0.45-0.6 m above the base, 0.6 m wide.
  std::array<Eigen::Vector3d, kMaxPathWaypoints> p_base_m{{
      {0.60, -0.30, 0.45},
      {0.70, -0.30, 0.60},
      {0.70, 0.30, 0.60},
      {0.60, 0.30, 0.45},
  }};
  // Flange orientation at every waypoint (base_R_flange). Identity = the flange hangs below the
  // wrist centre (tool pointing down), as at q = 0.
  std::array<Eigen::Quaterniond, kMaxPathWaypoints> r_base{};
  double speed_mps = 0.5;   // EE cruise speed along a segment
  double accel_mps2 = 1.5;  // EE acceleration / deceleration
  double angular_speed_radps = 1.5;
  double angular_accel_radps2 = 4.0;
  double dwell_s = 0.2;  // standstill at every waypoint

  PathConfig() {
    for (auto& r : r_base) r = Eigen::Quaterniond::Identity();
  }
};

struct RobotConfig {
  DhTable dh = kGrb3016Dh;
  JointLimits limits;
  CapsuleSet capsules;
  IkParams ik;
  PathConfig path;
  // Joint vector the arm is assumed to start in (the IK seed of the path's first waypoint).
  JointVector home_q_rad = joint_vector(0.0, deg_to_rad(10), deg_to_rad(-10), 0.0, 0.0, 0.0);
};

}  // namespace aca
