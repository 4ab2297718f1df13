#pragma once
#include "firmware/control/config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads the [operator] table of the config into out (defaults stay where keys are absent).
void read_operator_config(Section& section, OperatorConfig& out);
// Reads the [inputs] table: the enabling and e-stop inputs.
void read_inputs_config(Section& section, SafetyInputsConfig& out);
// Reads the [commissioning] table: the record aca run needs and the cell's fence.
void read_commissioning_config(Section& section, CommissioningConfig& out);

}  // namespace aca::config
