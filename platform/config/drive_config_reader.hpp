#pragma once
#include "firmware/drives/drive_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [drive] table of the config into out (defaults stay where keys are absent).
void read_drive_config(Section& section, DriveConfig& out);

}  // namespace aca::config
