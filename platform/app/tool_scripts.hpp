#pragma once
// The plot scripts (tools/*.py, matplotlib) that aca sim, cycletime and perceive run. No path is
// compiled in, so the binary works wherever it is copied or installed: ACA_TOOLS_DIR in the
// environment wins, then the build tree's copy beside the binary (build/tools), then the
// installed layout (/usr/bin/aca -> /usr/share/aca/tools).
#include <string>

namespace aca::app {

// The folder holding the scripts; empty (and `searched` lists where it looked) when none has.
std::string tools_dir(std::string* searched = nullptr);

// Runs `/usr/bin/python3 TOOLS/script arguments` (Debian's python, the one python3-matplotlib
// serves); false, with the reason on stderr, when the script is missing or fails.
bool run_tool_script(const char* command_name, const char* script, const std::string& arguments);

}  // namespace aca::app
