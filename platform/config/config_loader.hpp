#pragma once
// Loads and validates the controller config (TOML). One error, one line:
// "FILE:LINE: KEY: what is wrong"; the caller exits with status 2.
#include <optional>
#include <string>
#include <string_view>

#include "firmware/control/config.hpp"
#include "platform/config/parameter_catalog.hpp"

namespace aca::config {

inline constexpr double kMaxBusLoad = 0.70;

struct LoadResult {
  std::optional<Config> config;  // set when the file is valid
  std::string error;             // otherwise the one-line message
};

LoadResult load_config(const std::string& path);
// The same from text already in memory (path names it in messages): the fuzzers' entry.
LoadResult load_config_text(std::string_view text, const std::string& path);

// Every key the loader reads, with its default, range and meaning (docs/config.md).
ParameterCatalog describe_config();

}  // namespace aca::config
