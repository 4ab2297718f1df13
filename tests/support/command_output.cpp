#include "tests/support/command_output.hpp"

#include <sys/wait.h>

#include <cstdio>

namespace aca::test {

CommandOutput run_with_output(const std::string& command_line) {
  CommandOutput r;
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) r.output += buffer;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace aca::test
