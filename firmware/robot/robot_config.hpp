#pragma once
// Configuration of the arm model (D-H table, limits, link capsules, working path).
// Owned by the robot module; filled in by platform/config/robot_config_reader.cpp.

namespace aca {

struct RobotConfig {};

}  // namespace aca
