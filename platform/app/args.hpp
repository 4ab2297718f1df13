#pragma once
// Command-line options of the form --name VALUE and --flag; anything else is an error (exit 2).
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>

namespace aca::app {

class Args {
 public:
  // value_options take a value, flag_options do not. On a bad command line, ok() is false and
  // error() says why.
  Args(int argc, char** argv, std::initializer_list<const char*> value_options,
       std::initializer_list<const char*> flag_options = {});
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  // Parses an unsigned integer value within [min, max]; false (and an error) when malformed, out
  // of range, or beyond 64 bits (strtoull would saturate, and a narrowing cast would wrap).
  bool get_u64(const std::string& name, std::uint64_t& out, std::uint64_t min = 0,
               std::uint64_t max = UINT64_MAX);

 private:
  std::map<std::string, std::string> values_;
  std::string error_;
};

}  // namespace aca::app
