#include "platform/config/text_file.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <memory>

namespace aca::config {

bool read_text_file(const std::string& path, std::size_t max_bytes, std::string& text,
                    std::string& error) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    error = "cannot open the file";
    return false;
  }
  if (S_ISDIR(info.st_mode)) {
    error = "is a directory, not a file";
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    error = "is not a regular file";
    return false;
  }
  if (static_cast<std::size_t>(info.st_size) > max_bytes) {
    error = "is larger than the " + std::to_string(max_bytes) + "-byte limit";
    return false;
  }
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) {
    error = "cannot open the file";
    return false;
  }
  text.resize(static_cast<std::size_t>(info.st_size));
  // The file may have changed since stat(): keep what was read, never more than the limit.
  const std::size_t got = std::fread(text.data(), 1, text.size(), file.get());
  text.resize(got);
  return true;
}

}  // namespace aca::config
