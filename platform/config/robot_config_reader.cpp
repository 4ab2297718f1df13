#include "platform/config/robot_config_reader.hpp"

namespace aca::config {

void read_robot_config(Section& /*section*/, RobotConfig& /*out*/) {}

}  // namespace aca::config
