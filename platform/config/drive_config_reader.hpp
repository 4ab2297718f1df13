#pragma once
#include "firmware/drives/drive_config.hpp"
#include "firmware/robot/robot_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [drive] table of the config into out (defaults stay where keys are absent).
void read_drive_config(Section& section, DriveConfig& out);

// The drive master's feedback plausibility from the arm's joint limits (docs/drives.md,
// "Implausible feedback"): the range widened by kFeedbackRangeMarginRad (the hard stops sit a
// little beyond the software limits, and a quick stop may overshoot these), speed up to
// kFeedbackSpeedFactor x qd_max, acceleration up to kFeedbackAccelFactor x qdd_max (a drive's
// quick-stop ramp is its own parameter, steeper than the planner's limit).
inline constexpr double kFeedbackRangeMarginRad = 0.2;
inline constexpr double kFeedbackSpeedFactor = 2.0;
inline constexpr double kFeedbackAccelFactor = 10.0;
void set_feedback_plausibility(const JointLimits& limits, DriveConfig& out);

}  // namespace aca::config
