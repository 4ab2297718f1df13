#pragma once
// Where tests find the sources, the build, the aca binary and the shared data.
#include <cstdlib>
#include <string>

namespace aca::test {

inline std::string source_dir() {
  return ACA_SOURCE_DIR;
}
inline std::string binary_dir() {
  return ACA_BINARY_DIR;
}
inline std::string aca_binary() {
  const char* env = std::getenv("ACA_BINARY");
  return env != nullptr ? env : std::string(ACA_BINARY_DIR) + "/aca";
}
inline std::string shared_dir() {
  const char* env = std::getenv("ACA_SHARED_DIR");
  return env != nullptr ? env : std::string(ACA_SOURCE_DIR) + "/../shared";
}

}  // namespace aca::test
