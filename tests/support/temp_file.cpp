#include "tests/support/temp_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace aca::test {

std::string write_temp_file(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("aca_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace aca::test
