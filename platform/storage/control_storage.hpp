#pragma once
// The firmware's big state (ControlStorage: UKF, planners, perception, telemetry ring), one per
// process. The box runner, the simulated cell and `aca perceive` never run together in one
// process, so they share it, as the box itself has exactly one: that keeps .aca_rt_state within
// its RAM budget (linker/rt_state.ld) now that perception's ~2.7 MB is part of it.
#include "firmware/control/control_loop.hpp"

namespace aca::platform {

ControlStorage& control_storage();

}  // namespace aca::platform
