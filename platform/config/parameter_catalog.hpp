#pragma once
// The config's parameters as data: one row per key (name, type, unit, default, range, meaning),
// recorded by the same reader calls that validate a file. A reader line such as
//   s.doc("control period").real("period_ms", period_ms, 0.25, 100.0);
// is the key's one home: its name, range and meaning are there, its default is the firmware
// struct's, its unit follows from the name's suffix (_m, _s, _mps, ...). Reading a
// default-constructed config in describe mode (describe_config) gives every row; docs/config.md
// is generated from them (aca check-config --doc), and a test fails when it is stale. The idea of
// PX4's parameters.yaml and ArduPilot's @Param blocks, kept beside the code that reads the key.
#include <string>
#include <string_view>
#include <vector>

namespace aca::config {

struct ParameterRow {
  std::string key;   // dotted, e.g. "safety.rules.d_obs_m"; "[]" marks an array of tables
  std::string type;  // real, integer, bool, text, choice, real[N]
  std::string unit;  // from the key's suffix; empty for dimensionless values
  std::string default_value;
  std::string range;
  std::string doc;
};

using ParameterCatalog = std::vector<ParameterRow>;

// The unit a key's name states by its suffix ("" when it states none).
std::string unit_of(std::string_view key);

// docs/config.md from the catalog: one table per config section, in reading order.
std::string config_markdown(const ParameterCatalog& catalog);

}  // namespace aca::config
