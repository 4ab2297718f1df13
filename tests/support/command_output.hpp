#pragma once
// Runs a shell command line and collects everything it writes (stdout and stderr together), for
// the tests that drive the aca binary or a child process and read what it printed.
#include <string>

namespace aca::test {

struct CommandOutput {
  int exit_code = -1;  // -1: it did not exit normally (signal) or could not be started
  std::string output;
};

CommandOutput run_with_output(const std::string& command_line);

}  // namespace aca::test
