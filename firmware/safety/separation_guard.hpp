#pragma once
// Separation monitoring: the ISO/TS 15066 protective separation distance, computed every cycle,
// and the last check before a set-point goes out.
//
// S_p = S_h + S_r + S_s + C + Z_d + Z_r (ISO/TS 15066:2016, 5.5.4, constant-speed form):
//   T_r = one control cycle + sensor latency (the time before the arm starts reacting),
//   T_s = the arm's stopping time from its present joint speeds at the drives' deceleration
//         limits (max_j |qd_j| / qdd_max_j),
//   S_h = v_h (T_r + T_s): the human's travel while the arm reacts and stops (v_h = 1.6 m/s,
//         ISO 13855, or the tracked approach speed when configured),
//   S_r = v_r T_r: the arm's travel before it reacts (v_r = its speed towards the human),
//   S_s = v_r T_s / 2: its stopping distance at constant deceleration,
//   C   = intrusion distance (body parts the cylinders do not model),
//   Z_d = position uncertainty of the human (z_d_sigma tracked sigmas, at least z_d_min),
//   Z_r = position uncertainty of the robot.
//
// The guard: a set-point q_next is sent unchanged if, with the human grown by its position
// uncertainty (1 sigma of the tracking, at least the depth noise) and how far any of its tracked
// joints can move within T_r + T_s, and the arm grown by its stopping distance, every link stays at
// least D_HR_min away -- or if the step does not reduce that margin (retreating is always allowed).
// Otherwise the step is scaled down (bisection on the step length) to the longest step that passes,
// and to zero when none does. Anyone untracked counts as one point grown at the ISO 13855 speed.
#include <Eigen/Core>

#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/safety_config.hpp"

namespace aca {

struct ProtectiveSeparation {
  double t_react_s = 0.0, t_stop_s = 0.0;
  double v_h_mps = 0.0, v_r_mps = 0.0;
  double s_h_m = 0.0, s_r_m = 0.0, s_s_m = 0.0, c_m = 0.0, z_d_m = 0.0, z_r_m = 0.0;
  double total_m = 0.0;
};

// Stopping time of the arm from qd at the joints' deceleration limits.
double stopping_time_s(const JointLimits& limits, const JointVector& qd_radps);

// v_h_tracked: the tracked approach speed; v_r: the arm's speed towards the human (>= 0);
// joint_sigma_m: largest tracked joint position standard deviation.
ProtectiveSeparation protective_separation(const SeparationConfig& config, double v_h_tracked_mps,
                                           double v_r_mps, double t_stop_s, double joint_sigma_m);

// What the guard needs of the people: the tracked person's cylinders, fastest joint speed and
// optional depth point; optionally the nearest point of anyone untracked, whose speed nobody
// knows (it grows at untracked_speed_mps, the ISO 13855 walking speed).
struct HumanObstacle {
  bool present = false;
  const BodyCylinders* cylinders = nullptr;
  double max_speed_mps = 0.0;
  double position_uncertainty_m = 0.0;  // how far the cylinders may be off the true body
  bool has_depth_point = false;
  Eigen::Vector3d depth_point_base_m = Eigen::Vector3d::Zero();
  bool has_untracked_point = false;
  Eigen::Vector3d untracked_point_base_m = Eigen::Vector3d::Zero();
  double untracked_speed_mps = 0.0;
};

// Smallest surface distance of the arm at q to the people (cylinders and points).
double arm_separation(const RobotModel& model, const JointVector& q, const HumanObstacle& human);

struct GuardResult {
  double scale = 1.0;          // applied to the step (1 = unchanged, 0 = held)
  bool limited = false;        // scale < 1
  double margin_now_m = 0.0;   // grown separation at q (minus nothing): >= d_min is safe
  double margin_next_m = 0.0;  // at the set-point that goes out
  JointVector q_next_rad = JointVector::Zero();
};

// q: present joints; q_next: the planner's set-point; qd: the commanded velocity (stopping time);
// t_react_s: cycle + sensor latency.
GuardResult guard_step(const RobotModel& model, const JointVector& q, const JointVector& q_next,
                       const JointVector& qd_radps, const HumanObstacle& human, double d_min_m,
                       double t_react_s);

// qd clipped, joint by joint, to what the drives can reach from qd_last in one cycle
// (|qd - qd_last| <= qdd_max dt).
JointVector reachable_velocity(const JointLimits& limits, const JointVector& qd_last,
                               const JointVector& qd, double dt_s);

// Whether qd is qd_last braked as hard as the drives can: every joint slowed by exactly
// qdd_max dt, or brought to rest (no joint speeding up or reversing). The safety figures count
// closing-in motion of such a step apart: no set-point the drives can follow avoids it.
bool braking_at_limits(const JointLimits& limits, const JointVector& qd_last, const JointVector& qd,
                       double dt_s);

// The guard over set-points the drives can follow: a scale s of the planner's velocity qd becomes
// reachable_velocity(qd_last, s qd), the set-point q + that dt (within the position limits). The
// margins are judged on the velocity the arm will really have, so a stop the drives cannot make
// in one cycle is neither sent (it would trip their following-error window) nor assumed: at
// s = 0 the arm brakes at its limits. q_next_rad is the set-point to send.
GuardResult guard_reachable_step(const RobotModel& model, const JointVector& q,
                                 const JointVector& qd, const JointVector& qd_last, double dt_s,
                                 const HumanObstacle& human, double d_min_m, double t_react_s);

// Position sigma of a bone's two tracked joints (sqrt of their largest covariance diagonal
// entry): Z_d of the body part that governs the separation. A hand the filter has lost must not
// widen the zone around the trunk that is in front of the arm.
double bone_sigma_m(const std::array<Eigen::Matrix3d, kJointCount>& joint_cov_base_m2, int bone);

}  // namespace aca
