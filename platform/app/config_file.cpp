// The config file a command was given: loaded, or refused with its reason (file:line: key).
#include <cstdio>

#include "platform/app/commands.hpp"
#include "platform/config/config_loader.hpp"

namespace aca::app {

bool load_config_or_report(const std::string& path, Config& config) {
  const config::LoadResult loaded = config::load_config(path);
  if (!loaded.config) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return false;
  }
  config = *loaded.config;
  return true;
}

}  // namespace aca::app
