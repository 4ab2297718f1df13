#pragma once
// The keys that must be measured on the real cell (docs/commissioning.md): their shipped values
// are the simulated cell's or the data sheet's assumptions. config/box.toml marks each of them
// with a trailing `# MEASURE` comment (a test holds the file to this list), and
// `aca check-config` warns about each one that still has its shipped default on a cell that
// needs commissioning.
#include <span>
#include <string>
#include <vector>

#include "firmware/control/config.hpp"

namespace aca::config {

struct MeasuredKey {
  const char* key;   // dotted TOML path, e.g. "drives.joints.direction"
  const char* what;  // how it is measured
  bool (*at_default)(const Config& config);
};

// The one list.
std::span<const MeasuredKey> measured_keys();

// The keys of measured_keys() whose value in config is still the default.
std::vector<const MeasuredKey*> measured_keys_at_default(const Config& config);

}  // namespace aca::config
