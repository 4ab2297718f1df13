#pragma once
#include "firmware/tracking/tracking_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [tracking] table of the config into out (defaults stay where keys are absent).
void read_tracking_config(Section& section, TrackingConfig& out);

}  // namespace aca::config
