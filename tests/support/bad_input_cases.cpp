#include "tests/support/bad_input_cases.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/support/paths.hpp"

namespace aca::test {

std::vector<BadInputCase> bad_input_cases(const std::string& folder) {
  std::vector<BadInputCase> cases;
  for (const auto& entry :
       std::filesystem::directory_iterator(source_dir() + "/tests/data/" + folder)) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    if (first.rfind(tag, 0) != 0) continue;
    const std::string expect = first.substr(tag.size());
    // "LINE: KEY: text" -> prefix "PATH:LINE: KEY", text
    const auto second_colon = expect.find(": ", expect.find(": ") + 2);
    BadInputCase c;
    c.path = entry.path().string();
    c.expected_prefix = c.path + ":" + expect.substr(0, second_colon);
    c.expected_text = second_colon == std::string::npos ? "" : expect.substr(second_colon + 2);
    cases.push_back(c);
  }
  std::sort(cases.begin(), cases.end(),
            [](const BadInputCase& a, const BadInputCase& b) { return a.path < b.path; });
  return cases;
}

int run_command(const std::string& command, std::string* stderr_text) {
  const std::string err_file = std::filesystem::temp_directory_path().string() + "/aca_cmd_" +
                               std::to_string(::getpid()) + ".err";
  const int status = std::system((command + " >/dev/null 2>" + err_file).c_str());
  if (stderr_text != nullptr) {
    std::ifstream in(err_file);
    stderr_text->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace aca::test
