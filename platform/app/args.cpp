#include "platform/app/args.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace aca::app {

Args::Args(int argc, char** argv, std::initializer_list<const char*> value_options,
           std::initializer_list<const char*> flag_options) {
  auto listed = [](std::initializer_list<const char*> list, const char* name) {
    for (const char* o : list) {
      if (std::strcmp(o, name) == 0) return true;
    }
    return false;
  };
  for (int i = 1; i < argc && error_.empty(); ++i) {
    const char* arg = argv[i];
    if (std::strncmp(arg, "--", 2) != 0) {
      error_ = std::string("unexpected argument '") + arg + "'";
    } else if (listed(value_options, arg + 2)) {
      if (i + 1 >= argc) {
        error_ = std::string(arg) + " needs a value";
      } else {
        values_[arg + 2] = argv[++i];
      }
    } else if (listed(flag_options, arg + 2)) {
      values_[arg + 2] = "1";
    } else {
      error_ = std::string("unknown option '") + arg + "'";
    }
  }
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

bool Args::get_u64(const std::string& name, std::uint64_t& out, std::uint64_t min,
                   std::uint64_t max) {
  const std::string text = get(name);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-' || text[0] == '+' || text[0] == ' ' ||
      errno == ERANGE || v < min || v > max) {
    error_ = "--" + name + ": not an integer within " + std::to_string(min) + "-" +
             std::to_string(max) + ": '" + text + "'";
    return false;
  }
  out = v;
  return true;
}

}  // namespace aca::app
