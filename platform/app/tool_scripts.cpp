#include "platform/app/tool_scripts.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace aca::app {
namespace {

namespace fs = std::filesystem;

// The marker every tools folder has: the run plot.
bool has_scripts(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "plot_run.py", ec);
}

}  // namespace

std::string tools_dir(std::string* searched) {
  std::string tried;
  if (const char* env = std::getenv("ACA_TOOLS_DIR"); env != nullptr && *env != '\0') {
    if (has_scripts(env)) return env;
    tried += std::string(env) + " (ACA_TOOLS_DIR) ";
  }
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& dir : {exe_dir / "tools", exe_dir.parent_path() / "share/aca/tools"}) {
    if (has_scripts(dir)) return dir.string();
    tried += dir.string() + " ";
  }
  if (searched != nullptr) *searched = tried;
  return "";
}

bool run_tool_script(const char* command_name, const char* script, const std::string& arguments) {
  std::string searched;
  const std::string dir = tools_dir(&searched);
  if (dir.empty()) {
    std::fprintf(stderr, "aca %s: no plot scripts found (looked in %s); set ACA_TOOLS_DIR\n",
                 command_name, searched.c_str());
    return false;
  }
  const std::string command = "/usr/bin/python3 '" + dir + "/" + script + "' " + arguments;
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "aca %s: %s failed (it needs python3-matplotlib)\n", command_name,
                 command.c_str());
    return false;
  }
  return true;
}

}  // namespace aca::app
