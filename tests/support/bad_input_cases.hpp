#pragma once
// Malformed input files under tests/data/<folder>/ each start with a line
//   # expect: LINE: KEY: text
// naming the one error the loader must give. These helpers list and parse them, so adding a
// case is adding a file.
#include <string>
#include <vector>

namespace aca::test {

struct BadInputCase {
  std::string path;
  std::string expected_prefix;  // "PATH:LINE: KEY"
  std::string expected_text;    // must appear after the prefix
};

std::vector<BadInputCase> bad_input_cases(const std::string& folder);

// Runs a command line, returns its exit status and what it wrote to stderr.
int run_command(const std::string& command, std::string* stderr_text);

}  // namespace aca::test
