#pragma once
// The two strategies behind plan_step(). Internal to firmware/planning.
#include "firmware/planning/plan.hpp"

namespace aca::planning {

PlanStep apf_step(const PlanInput& in, PlannerState& state);     // apf.cpp: the paper's method
PlanStep flacco_step(const PlanInput& in, PlannerState& state);  // flacco.cpp: the baseline

}  // namespace aca::planning
