#include <cstdio>
#include <string_view>

#include "platform/app/commands.hpp"
#include "platform/config/config_loader.hpp"

namespace aca::app {

namespace {

constexpr const char* kUsage =
    "usage: aca check-config FILE   validate a config file\n"
    "       aca check-config --doc   print docs/config.md: every key, its default, range, "
    "meaning\n";

}  // namespace

const char* const kCheckConfigUsage = kUsage;

int cmd_check_config(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--doc") {
    std::fputs(config::config_markdown(config::describe_config()).c_str(), stdout);
    return 0;
  }
  if (argc == 2 && std::string_view(argv[1]) == "--help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc != 2) {
    std::fputs(kUsage, stderr);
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
