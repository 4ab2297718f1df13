#pragma once
// The working path: a closed polygon through the configured waypoints (flange poses, base frame)
// that the arm repeats. Progress is the arc length s in [0, length): the flange position is
// piecewise linear in s, its orientation turns about a fixed axis per segment (slerp), and the
// arm stops at every waypoint (pick-and-place), dwells, and moves on, so no corner needs an
// infinite acceleration.
//
// Time parameterisation: per segment a trapezoidal speed profile in s, bounded by the EE speed
// and acceleration and by the angular speed and acceleration (through the segment's turn per
// metre). advance() integrates it from any (s, s_dot), so avoidance can leave the path and later
// rejoin it at closest_progress() from standstill. Joint limits: see path_check.hpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>

#include "firmware/robot/ik.hpp"
#include "firmware/robot/robot_config.hpp"

namespace aca {

struct PathState {
  double s_m = 0.0;           // progress (arc length from waypoint 0)
  double s_dot_mps = 0.0;     // progress rate
  double dwell_left_s = 0.0;  // standstill remaining at the waypoint just reached
};

struct PathSample {
  Eigen::Vector3d p_base_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d tangent_base = Eigen::Vector3d::Zero();  // dp/ds (unit)
  Eigen::Vector3d w_per_m_base = Eigen::Vector3d::Zero();  // angular velocity per unit s_dot
  int segment = 0;                                         // from waypoint `segment` to the next
};

class WorkingPath {
 public:
  // The config must be valid (the reader checks: >= 2 waypoints, segments >= 1 cm).
  explicit WorkingPath(const PathConfig& config);

  double length_m() const { return length_m_; }
  int segments() const { return count_; }
  // Progress of waypoint i.
  double waypoint_progress(int i) const;
  // Time of one undisturbed cycle (profiles + dwells), from the analytic trapezoids.
  double cycle_time_s() const;

  PathSample sample(double s_m) const;
  // Pose at the state's progress with the velocity feed-forward of its progress rate.
  PoseTarget target(const PathState& state) const;
  // Moves the state on by dt. speed_scale in (0, 1] slows the profile (e.g. the IK's
  // velocity_scale, or a safety override); v_limit_mps caps the progress rate, the flange's
  // speed along the path, in m/s (reduced speed).
  void advance(PathState& state, double dt_s, double speed_scale = 1.0,
               double v_limit_mps = std::numeric_limits<double>::infinity()) const;
  // Progress of the path point closest to p_base (for rejoining).
  double closest_progress(const Eigen::Vector3d& p_base) const;

  // Scales the time law: speeds by k, accelerations by k^2 (k in (0, 1]; used to fit the joint
  // limits). Scales compose.
  void scale_time(double k);
  double time_scale() const { return time_scale_; }

 private:
  struct Segment {
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    double s0 = 0.0;
    double length = 0.0;
    Eigen::Quaterniond r0 = Eigen::Quaterniond::Identity();
    Eigen::Vector3d turn_per_m = Eigen::Vector3d::Zero();  // rotation vector per metre of s
    double v_max = 0.0;
    double a_max = 0.0;
  };
  double wrap(double s_m) const;
  int segment_at(double s_m) const;

  std::array<Segment, kMaxPathWaypoints> segments_{};
  int count_ = 0;
  double length_m_ = 0.0;
  double dwell_s_ = 0.0;
  double time_scale_ = 1.0;
};

}  // namespace aca
