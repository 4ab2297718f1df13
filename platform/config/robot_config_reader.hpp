#pragma once
#include "firmware/robot/robot_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [robot] table of the config into out (defaults stay where keys are absent).
void read_robot_config(Section& section, RobotConfig& out);

}  // namespace aca::config
