#pragma once
// Validating reader over a parsed TOML table: the one place that turns config and scenario files
// into the firmware's plain structs. Every getter checks type and range and records the first
// error as "FILE:LINE: KEY: what is wrong"; finish() reports any key that nobody read as unknown.
// Boot-time only: it allocates freely.
#include <toml++/toml.h>
#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "platform/config/parameter_catalog.hpp"

namespace aca::config {

// Collects the first error of a file; later errors are usually consequences of the first.
class ErrorSink {
 public:
  explicit ErrorSink(std::string file) : file_(std::move(file)) {}
  void report(std::int64_t line, std::string_view key, std::string_view message);
  bool ok() const { return message_.empty(); }
  const std::string& message() const { return message_; }
  const std::string& file() const { return file_; }
  // Describe mode: the readers run over an empty table and every getter adds its row to the
  // catalog instead of reading; errors are not reported (the defaults are what is described).
  void describe_into(ParameterCatalog* catalog) { catalog_ = catalog; }
  ParameterCatalog* catalog() const { return catalog_; }

 private:
  std::string file_;
  std::string message_;
  ParameterCatalog* catalog_ = nullptr;
};

class Section {
 public:
  // path is the dotted name of this table ("" for the root), used in messages.
  Section(ErrorSink& errors, const toml::table& table, std::string path);

  bool has(std::string_view key) const;
  // The meaning of the next key read, for the parameter catalog (docs/config.md).
  Section& doc(std::string_view meaning) {
    doc_ = meaning;
    return *this;
  }
  // Absent keys leave out unchanged (its default) unless required; a present key of the wrong
  // type or out of [min, max] is an error.
  void real(std::string_view key, double& out, double min, double max, bool required = false);
  void integer(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max,
               bool required = false);
  template <typename Int>
  void integer_as(std::string_view key, Int& out, std::int64_t min, std::int64_t max,
                  bool required = false) {
    std::int64_t v = static_cast<std::int64_t>(out);
    integer(key, v, min, max, required);
    out = static_cast<Int>(v);
  }
  void boolean(std::string_view key, bool& out);
  void text(std::string_view key, std::string& out, bool required = false);
  // Fixed-length array of reals, each within [min, max].
  void reals(std::string_view key, double* out, int count, double min, double max,
             bool required = false);
  void vec3(std::string_view key, Eigen::Vector3d& out, double min, double max,
            bool required = false);
  // A string that must be one of the given names.
  template <typename Enum>
  void choice(std::string_view key, Enum& out,
              std::initializer_list<std::pair<std::string_view, Enum>> options) {
    if (describing()) {
      std::string names, current;
      for (const auto& [option, value] : options) {
        names += names.empty() ? "" : ", ";
        names += option;
        if (value == out) current = option;
      }
      return describe(key, "choice", current, names);
    }
    std::string name;
    text(key, name);
    if (name.empty()) return;
    for (const auto& [option, value] : options) {
      if (option == name) {
        out = value;
        return;
      }
    }
    std::string allowed;
    for (const auto& option : options) {
      allowed += allowed.empty() ? "" : ", ";
      allowed += option.first;
    }
    error_at(key, "must be one of: " + allowed);
  }

  // Sub-table; an absent one reads as an empty table (so its keys keep their defaults).
  Section sub(std::string_view key);
  // Calls fn(Section&) for every table of the array of tables [[key]]; returns how many.
  template <typename Fn>
  int each(std::string_view key, Fn&& fn) {
    const toml::node* node = mark(key);
    if (node == nullptr && describing()) {
      // One element, with its defaults, stands for every element of the array.
      static const toml::table kEmpty;
      Section s(errors_, kEmpty, full(key) + "[]");
      fn(s);
      return 0;
    }
    if (node == nullptr) return 0;
    const toml::array* array = node->as_array();
    if (array == nullptr) {
      error_at(key, "must be an array of tables ([[" + full(key) + "]])");
      return 0;
    }
    int n = 0;
    for (const toml::node& element : *array) {
      const toml::table* table = element.as_table();
      if (table == nullptr) {
        error_node(element, key, "every element must be a table");
        return n;
      }
      Section s(errors_, *table, full(key) + "[" + std::to_string(n) + "]");
      fn(s);
      s.finish();
      ++n;
    }
    return n;
  }

  // Reports every key of this table that no getter asked for.
  void finish();

  // For checks that span several keys.
  void error_at(std::string_view key, std::string_view message);
  void error_here(std::string_view message);
  std::int64_t line_of(std::string_view key) const;
  ErrorSink& errors() { return errors_; }

  // Describe mode (ErrorSink::describe_into): readers whose keys are read only when present ask
  // this, so that the catalog has those keys too.
  bool describing() const { return errors_.catalog() != nullptr; }

 private:
  void describe(std::string_view key, std::string type, std::string default_value,
                std::string range);
  const toml::node* mark(std::string_view key);
  void error_node(const toml::node& node, std::string_view key, std::string_view message);
  void missing(std::string_view key);
  std::string full(std::string_view key) const;

  ErrorSink& errors_;
  const toml::table& table_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  std::string_view doc_;
};

// Parses TOML text (path names it in messages); on a syntax error, or text that toml++ must not
// see (toml_guard.hpp), reports it into errors and returns an empty table.
toml::table parse_text(std::string_view text, const std::string& path, ErrorSink& errors);
// The same for a file: not a regular file, or larger than kMaxTomlBytes, is an error at line 0.
toml::table parse_file(const std::string& path, ErrorSink& errors);

}  // namespace aca::config
