#pragma once
// Reduced speed (ISO 10218-1 5.6, docs/operator.md): the TCP's hold speed and the cap on a joint
// step. One copy, used by the control loop's cycle and by commissioning's jogs
// (platform/commission).
#include "core/arm.hpp"
#include "firmware/control/operator_config.hpp"
#include "firmware/robot/kinematics.hpp"

namespace aca {

// The speed the TCP is held to in reduced speed: a little below the limit, since the drives lag
// the set-point and catch up (measured in the cell: up to 7 % above the commanded speed) and the
// kinematics are not linear in the step.
inline constexpr double kReducedSpeedMargin = 0.9;
inline double reduced_speed_hold_mps(const OperatorConfig& config) {
  return kReducedSpeedMargin * config.reduced_speed_mps;
}

// q_to_rad scaled back towards q_from_rad along the same joint direction until the flange (the
// TCP: the path is the flange's) moves at most max_step_m between the two.
JointVector limit_flange_step(const RobotModel& robot, const JointVector& q_from_rad,
                              const JointVector& q_to_rad, double max_step_m);

}  // namespace aca
