#pragma once
// The last word on a joint set-point: whatever a planner asked for, the drives get only what
// the arm can do. The step is scaled as a whole (its direction kept) until every joint stays
// within qd_max and speeds up by at most qdd_max * dt per cycle; the position stays within its
// limits. Slowing down is never delayed: it is what the separation guard asks for. A planner
// step that would jump (an abrupt KEEP_AWAY from standstill) is rate-limited here instead of
// tripping the drives' following-error window.
#include "firmware/robot/robot_config.hpp"

namespace aca {

// Returns the limited velocity; q_next_rad = q + qd dt within the position limits.
JointVector limit_joint_motion(const JointLimits& limits, const JointVector& q_rad,
                               const JointVector& qd_previous_radps,
                               const JointVector& qd_wanted_radps, double dt_s,
                               JointVector& q_next_rad);

}  // namespace aca
