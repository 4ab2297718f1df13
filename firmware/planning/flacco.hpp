#pragma once
// The Flacco et al. 2012 repulsive-velocity magnitude (flacco.cpp has the whole baseline).
#include "firmware/planning/planning_config.hpp"

namespace aca {

// V_max / (1 + exp((|D| 2/rho - 1) alpha)): ~V_max at contact, V_max / 2 at |D| = rho / 2,
// ~0 beyond rho.
double flacco_repulsive_magnitude(const FlaccoConfig& config, double distance_m);

}  // namespace aca
