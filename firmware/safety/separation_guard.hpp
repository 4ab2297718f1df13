#pragma once
// Speed and separation monitoring (ISO/TS 15066:2016, 5.5.4): the protective separation
// distance, computed every cycle, and the last check on every set-point.
//
// S_p = S_h + S_r + S_s + C + Z_d + Z_r (5.5.4.2, constant-speed form), each term a function of
// its own below (docs/avoidance.md: clause and source of every number):
//   T_r = sensing latency + perception + reaction cycles + bus   (reaction_time_s)
//   T_s = the arm's stopping time from its present joint speeds at the drives' quick-stop
//         deceleration (stopping_time_s)
//   S_h = v_h (T_r + T_s), v_h = the tracked speed towards the robot + k sigma while the track
//         is confirmed and consistent, else the ISO 13855 1.6 m/s (human_speed)
//   S_r = v_r T_r, S_s = v_r T_s / 2 (constant deceleration), v_r = the arm's speed
//   C   = intrusion distance, Z_d = z_d_sigma tracked sigmas (>= z_d_min), Z_r = robot's.
//
// The guard holds every set-point so that each person's separation stays at least S_p (on top of
// D_HR_min, the distance the cell and the paper protect): the planner's step is scaled down
// (speed scaling, bisection on its length) and, when no scale passes, the arm brakes at the
// drives' limits (protective stop) -- whatever the rule table and the planner ask. A retreat
// passes: a step that increases the separation and brings no link closer to any body part (or
// point) within D_HR_min + S_p of it.
#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "core/nearest_slots.hpp"
#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/safety_config.hpp"
#include "firmware/tracking/human_tracker.hpp"

namespace aca {

// T_r of ISO/TS 15066 5.5.4.2: capture to the drives acting on the reaction.
double reaction_time_s(const SeparationConfig& config);

// T_s: stopping time of the arm from qd at the drives' quick-stop deceleration (the slowest
// joint decides).
double stopping_time_s(const JointVector& stop_decel_radps2, const JointVector& qd_radps);

// Where v_h came from.
enum class HumanSpeedSource : std::uint8_t {
  kTracked,       // confirmed, consistent track: estimate towards the robot + k sigma
  kUntracked,     // nobody tracks the person (ISO 13855)
  kFirstFrames,   // the track has fewer than confirm_frames consecutive updates (ISO 13855)
  kDropout,       // the last measurement is older than the latency allows (ISO 13855)
  kInconsistent,  // the last update's innovation or gate disagreed (ISO 13855)
};
const char* human_speed_source_name(HumanSpeedSource s);

struct HumanSpeed {
  double v_h_mps = 1.6;
  HumanSpeedSource source = HumanSpeedSource::kUntracked;
};

// Whether the track may be believed, and if not why (the ISO speed then applies).
HumanSpeedSource track_trust(const SeparationConfig& config, const HumanEstimate* human);

// A tracked joint's speed towards the arm: its velocity along the unit vector to the nearest
// point of the arm's capsules, plus k sigma of it along the same vector, the sigma's share
// capped at design_speed_mps (the standard's speed: the track may lower v_h below it with
// confidence, and raise it only by what it measures); the fastest joint, never below 0 (base
// frame).
double tracked_speed_towards_mps(const ArmCapsules& caps, int n, const HumanEstimate& human,
                                 double sigma_k,
                                 double design_speed_mps = std::numeric_limits<double>::infinity());

// The second tracked person's chain is longer: his filter step follows the first's (at most
// kSecondTrackLagCycles more cycles until his measurement is fused), so his T_r counts those
// cycles too and his track is in a dropout that much later (docs/tracking.md, Two tracks).
SeparationConfig second_track_config(const SeparationConfig& config);

// v_h for the person: the tracked figure if the track is trusted, the ISO speed otherwise.
HumanSpeed human_speed(const SeparationConfig& config, const HumanEstimate* human,
                       const ArmCapsules& caps, int n);

// Z_d: z_d_sigma sigmas of the governing body part, at least the depth noise.
double position_uncertainty_m(const SeparationConfig& config, double sigma_m);

struct ProtectiveSeparation {
  double t_react_s = 0.0, t_stop_s = 0.0;
  double v_h_mps = 0.0, v_r_mps = 0.0;
  double s_h_m = 0.0, s_r_m = 0.0, s_s_m = 0.0, c_m = 0.0, z_d_m = 0.0, z_r_m = 0.0;
  double total_m = 0.0;
};

// S_p from its inputs: v_h (HumanSpeed), v_r (the arm's speed towards the human, clamped to
// >= 0), T_s, Z_d.
ProtectiveSeparation protective_separation(const SeparationConfig& config, double v_h_mps,
                                           double v_r_mps, double t_stop_s, double z_d_m);

// One person nobody tracks: his nearest point to the arm and how far it may be off the true
// body (Z_d). No track, so no speed of his own: every one is grown at the ISO 13855 speed.
struct UntrackedPoint {
  Eigen::Vector3d p_base_m = Eigen::Vector3d::Zero();
  double z_d_m = 0.0;
};
using UntrackedPoints = NearestSlots<UntrackedPoint>;

// The other tracked person (of two): his cylinders and point with his own v_h and Z_d; lagged:
// his S_p is taken with second_track_config (his track is the loop's second tracker).
struct TrackedBody {
  const BodyCylinders* cylinders = nullptr;
  double v_h_mps = 0.0;
  double z_d_m = 0.0;
  bool has_depth_point = false;
  Eigen::Vector3d depth_point_base_m = Eigen::Vector3d::Zero();
  bool lagged = false;
};

// What the guard needs of the people: the tracked person's cylinders and optional depth point
// with their v_h and Z_d (the one of two tracked who governs; the other in `second`); the nearest
// point of each person nobody tracks (v_h = the ISO speed, each with its Z_d), every one in the
// S_p check and in the retreat check.
struct HumanObstacle {
  bool present = false;
  const BodyCylinders* cylinders = nullptr;
  double v_h_mps = 0.0;  // the tracked person's (or, untracked, the ISO) speed towards the arm
  double z_d_m = 0.0;    // how far the cylinders may be off the true body
  bool has_depth_point = false;
  Eigen::Vector3d depth_point_base_m = Eigen::Vector3d::Zero();
  bool lagged = false;  // the governing tracked person is the second tracker's
  TrackedBody second;   // the other tracked person (nothing when both pointers are empty)
  UntrackedPoints untracked;
  double untracked_v_h_mps = 0.0;
};

// Smallest surface distance of the arm at q to the people (cylinders and points).
double arm_separation(const RobotModel& model, const JointVector& q, const HumanObstacle& human);

struct GuardResult {
  double scale = 1.0;            // applied to the step (1 = unchanged, 0 = braking)
  bool limited = false;          // scale < 1: speed scaling
  bool protective_stop = false;  // no scale passed: braking at the drives' limits
  double margin_now_m = 0.0;     // separation minus S_p at q: >= d_min is safe
  double margin_next_m = 0.0;    // at the set-point that goes out
  JointVector q_next_rad = JointVector::Zero();
};

// The guard on a plain step: q, q_next, the commanded velocity qd (for T_s and v_r).
GuardResult guard_step(const RobotModel& model, const SeparationConfig& config,
                       const JointVector& q, const JointVector& q_next, const JointVector& qd_radps,
                       const HumanObstacle& human, double d_min_m);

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
// s = 0 the arm brakes at its limits (the protective stop). q_next_rad is the set-point to send.
GuardResult guard_reachable_step(const RobotModel& model, const SeparationConfig& config,
                                 const JointVector& q, const JointVector& qd,
                                 const JointVector& qd_last, double dt_s,
                                 const HumanObstacle& human, double d_min_m);

// Position sigma of a bone's two tracked joints (sqrt of their largest covariance diagonal
// entry): Z_d of the body part that governs the separation. A hand the filter has lost must not
// widen the zone around the trunk that is in front of the arm.
double bone_sigma_m(const std::array<Eigen::Matrix3d, kJointCount>& joint_cov_base_m2, int bone);

}  // namespace aca
