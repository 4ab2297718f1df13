#pragma once
#include "firmware/planning/planning_config.hpp"
#include "firmware/safety/safety_config.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {

// Reads [safety.rules], [safety.separation] and [safety.speed_filter] (the caller passes the
// [safety] section) into out; defaults stay where keys are absent. The paper's parameters
// (d_hr_min) bound some keys, so they are read first.
void read_safety_tuning(Section& safety, const SafetyParams& params, RuleTableConfig& rules,
                        SeparationConfig& separation, SpeedFilterConfig& speed_filter);

// Reads [planning.apf], [planning.flacco] and [planning] on_path_tolerance_m.
void read_planning_config(Section& planning, const SafetyParams& params,
                          const RuleTableConfig& rules, PlanningConfig& out);

}  // namespace aca::config
