#pragma once
// Randomised scenarios for property tests and `aca sim --suite N --seed S`: people approach the
// arm from random directions inside the Kinect's view, at speeds from 0 to 1.5 m/s, pause, speed
// up suddenly, leave; one or two of them; some runs with an injected fault. Scenario k of a
// suite depends only on (seed, k), so any one of them can be rerun alone.
#include <cstdint>

#include "firmware/control/config.hpp"
#include "platform/sim/scenario.hpp"

namespace aca::sim {

struct SuiteOptions {
  double duration_s = 20.0;
  double fault_probability = 0.15;
  double two_people_probability = 0.3;
  double max_speed_mps = 1.5;
};

Scenario random_scenario(const Config& config, std::uint64_t seed, int index,
                         const SuiteOptions& options = {});

}  // namespace aca::sim
