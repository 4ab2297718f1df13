#pragma once
// Inputs shared by the sim suite's tests: the simulated cell's config and a scenario from text.
#include <gtest/gtest.h>

#include <string>

#include "platform/config/config_loader.hpp"
#include "platform/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca::test {

inline Config sim_config() {
  const auto loaded = config::load_config(source_dir() + "/config/sim.toml");
  EXPECT_TRUE(loaded.config.has_value()) << loaded.error;
  return *loaded.config;
}

inline sim::Scenario scenario_from(const std::string& name, const std::string& toml) {
  const sim::ScenarioLoad s = sim::load_scenario(write_temp_file(name, toml));
  EXPECT_TRUE(s.ok) << s.error;
  return s.scenario;
}

}  // namespace aca::test
