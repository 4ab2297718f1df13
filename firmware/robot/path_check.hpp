#pragma once
// Boot-time check of the working path against the arm: it runs the CLIK along one whole cycle
// at the control period and measures what the path asks of the joints. fit_path_to_limits()
// slows the path's time law until the peak joint velocities and accelerations are within the
// limits, so the path is time-parameterised within both the EE and the joint limits.
#include "firmware/robot/path.hpp"

namespace aca {

struct PathCheck {
  bool start_reached = false;  // the IK from the seed converged on waypoint 0
  JointVector q_start = JointVector::Zero();
  int steps = 0;
  double max_position_error_m = 0.0;  // flange vs the path, over the cycle
  double max_orientation_error_rad = 0.0;
  double max_velocity_ratio = 0.0;      // max_j |qd_j| / qd_max_j
  double max_acceleration_ratio = 0.0;  // max_j |qdd_j| / qdd_max_j (finite differences)
  double min_velocity_scale = 1.0;      // lowest IK slow-down over the cycle
  double min_limit_distance_rad = 0.0;  // closest approach to any position limit
  unsigned clamped_joints = 0;          // joints that hit a position limit
};

PathCheck check_path(const RobotModel& model, const WorkingPath& path, const JointVector& seed,
                     double dt_s);

// Scales path's time law (at most `attempts` times) until check_path's ratios are <= 1.
PathCheck fit_path_to_limits(const RobotModel& model, WorkingPath& path, const JointVector& seed,
                             double dt_s, int attempts = 6);

}  // namespace aca
