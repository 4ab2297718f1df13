#include <cstdio>
#include <string_view>

#include "platform/app/commands.hpp"
#include "platform/commission/commissioning_record.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/config/measured_keys.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::app {

namespace {

constexpr const char* kUsage =
    "usage: aca check-config FILE   validate a config file\n"
    "       aca check-config --doc   print docs/config.md: every key, its default, range, "
    "meaning\n";

// On a cell that needs commissioning, one warning per key still at its shipped default:
// "FILE:LINE: KEY: warning: ..." (LINE 0: the key is not in the file). Not errors: exit 0.
void warn_unmeasured(const std::string& path, const Config& config) {
  if (!commission::commissioning_required(config)) return;
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  for (const config::MeasuredKey* k : config::measured_keys_at_default(config)) {
    const toml::node* node = table.at_path(k->key).node();
    const auto line = node != nullptr ? node->source().begin.line : 0;
    std::fprintf(stderr, "%s:%u: %s: warning: still the shipped default; measure on the cell: %s\n",
                 path.c_str(), static_cast<unsigned>(line), k->key, k->what);
  }
}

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
  warn_unmeasured(argv[1], *result.config);
  std::printf("%s: ok\n", argv[1]);
  return 0;
}

}  // namespace aca::app
