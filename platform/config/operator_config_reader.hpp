#pragma once
#include "firmware/control/operator_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [operator] table of the config into out (defaults stay where keys are absent).
void read_operator_config(Section& section, OperatorConfig& out);
// Reads the [inputs] table: the enabling and e-stop inputs.
void read_inputs_config(Section& section, SafetyInputsConfig& out);

}  // namespace aca::config
