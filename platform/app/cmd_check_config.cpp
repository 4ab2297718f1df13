#include <cstdio>

#include "platform/app/commands.hpp"
#include "platform/config/config_loader.hpp"

namespace aca::app {

int cmd_check_config(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: aca check-config FILE\n");
    return 2;
  }
  const config::LoadResult result = config::load_config(argv[1]);
  if (!result.config) {
    std::fprintf(stderr, "%s\n", result.error.c_str());
    return 2;
  }
  std::printf("%s: ok\n", argv[1]);
  return 0;
}

}  // namespace aca::app
