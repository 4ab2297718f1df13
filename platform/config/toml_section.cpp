#include "platform/config/toml_section.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "platform/config/text_file.hpp"
#include "platform/config/toml_guard.hpp"

namespace aca::config {

namespace {

// A quoted key may hold any character ("a\nb" is a key), and toml++ quotes the character it saw,
// a newline too: an error must stay one line, so control characters are written as \xNN.
std::string one_line(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7F) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned char>(c));
      out += escaped;
    }
  }
  return out;
}

}  // namespace

void ErrorSink::report(std::int64_t line, std::string_view key, std::string_view message) {
  if (!message_.empty() || catalog_ != nullptr) return;
  message_ = one_line(file_ + ":" + std::to_string(line) + ": " + std::string(key) + ": " +
                      std::string(message));
}

Section::Section(ErrorSink& errors, const toml::table& table, std::string path)
    : errors_(errors), table_(table), path_(std::move(path)) {}

std::string Section::full(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool Section::has(std::string_view key) const {
  return table_.get(key) != nullptr;
}

const toml::node* Section::mark(std::string_view key) {
  read_.emplace(key);
  return table_.get(key);
}

std::int64_t Section::line_of(std::string_view key) const {
  const toml::node* node = table_.get(key);
  const auto& source = node != nullptr ? node->source() : table_.source();
  return source.begin.line == 0 ? 1 : static_cast<std::int64_t>(source.begin.line);
}

void Section::error_at(std::string_view key, std::string_view message) {
  errors_.report(line_of(key), full(key), message);
}

void Section::error_here(std::string_view message) {
  errors_.report(table_.source().begin.line == 0 ? 1 : table_.source().begin.line,
                 path_.empty() ? "(file)" : path_, message);
}

void Section::error_node(const toml::node& node, std::string_view key, std::string_view message) {
  const auto line = node.source().begin.line;
  errors_.report(line == 0 ? line_of(key) : static_cast<std::int64_t>(line), full(key), message);
}

void Section::missing(std::string_view key) {
  error_at(key, "required key is missing");
}

namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string range_text(double min, double max) {
  return "must be within [" + number_text(min) + ", " + number_text(max) + "]";
}

std::string interval_text(double min, double max) {
  return number_text(min) + " to " + number_text(max);
}

std::string list_text(const double* values, int count) {
  std::string text = "[";
  for (int k = 0; k < count; ++k) text += (k > 0 ? ", " : "") + number_text(values[k]);
  return text + "]";
}

}  // namespace

void Section::describe(std::string_view key, std::string type, std::string default_value,
                       std::string range) {
  errors_.catalog()->push_back({full(key), std::move(type), unit_of(key), std::move(default_value),
                                std::move(range), std::string(doc_)});
  doc_ = {};
}

void Section::real(std::string_view key, double& out, double min, double max, bool required) {
  if (describing()) return describe(key, "real", number_text(out), interval_text(min, max));
  const toml::node* node = mark(key);
  if (node == nullptr) {
    if (required) missing(key);
    return;
  }
  std::optional<double> value;
  if (const auto* f = node->as_floating_point()) value = f->get();
  if (const auto* i = node->as_integer()) value = static_cast<double>(i->get());
  if (!value) return error_node(*node, key, "must be a number");
  if (!std::isfinite(*value)) return error_node(*node, key, "must be finite");
  if (*value < min || *value > max) return error_node(*node, key, range_text(min, max));
  out = *value;
}

void Section::integer(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max,
                      bool required) {
  if (describing()) {
    return describe(key, "integer", std::to_string(out),
                    std::to_string(min) + " to " + std::to_string(max));
  }
  const toml::node* node = mark(key);
  if (node == nullptr) {
    if (required) missing(key);
    return;
  }
  const auto* i = node->as_integer();
  if (i == nullptr) return error_node(*node, key, "must be an integer");
  if (i->get() < min || i->get() > max) {
    return error_node(*node, key,
                      "must be within [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  out = i->get();
}

void Section::boolean(std::string_view key, bool& out) {
  if (describing()) return describe(key, "bool", out ? "true" : "false", "true, false");
  const toml::node* node = mark(key);
  if (node == nullptr) return;
  const auto* b = node->as_boolean();
  if (b == nullptr) return error_node(*node, key, "must be true or false");
  out = b->get();
}

void Section::text(std::string_view key, std::string& out, bool required) {
  if (describing()) return describe(key, "text", "\"" + out + "\"", "");
  const toml::node* node = mark(key);
  if (node == nullptr) {
    if (required) missing(key);
    return;
  }
  const auto* s = node->as_string();
  if (s == nullptr) return error_node(*node, key, "must be a string");
  out = s->get();
}

void Section::reals(std::string_view key, double* out, int count, double min, double max,
                    bool required) {
  if (describing()) {
    return describe(key, "real[" + std::to_string(count) + "]", list_text(out, count),
                    interval_text(min, max));
  }
  const toml::node* node = mark(key);
  if (node == nullptr) {
    if (required) missing(key);
    return;
  }
  const auto* array = node->as_array();
  if (array == nullptr || static_cast<int>(array->size()) != count) {
    return error_node(*node, key, "must be an array of " + std::to_string(count) + " numbers");
  }
  for (int k = 0; k < count; ++k) {
    const toml::node& element = *array->get(static_cast<std::size_t>(k));
    std::optional<double> value;
    if (const auto* f = element.as_floating_point()) value = f->get();
    if (const auto* i = element.as_integer()) value = static_cast<double>(i->get());
    if (!value || !std::isfinite(*value)) {
      return error_node(element, key, "element " + std::to_string(k) + " must be a finite number");
    }
    if (*value < min || *value > max) {
      return error_node(element, key, "element " + std::to_string(k) + " " + range_text(min, max));
    }
    out[k] = *value;
  }
}

void Section::vec3(std::string_view key, Eigen::Vector3d& out, double min, double max,
                   bool required) {
  double v[3] = {out.x(), out.y(), out.z()};
  reals(key, v, 3, min, max, required);
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}

Section Section::sub(std::string_view key) {
  static const toml::table kEmpty;
  const toml::node* node = mark(key);
  if (node == nullptr) return Section(errors_, kEmpty, full(key));
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    error_node(*node, key, "must be a table");
    return Section(errors_, kEmpty, full(key));
  }
  return Section(errors_, *table, full(key));
}

void Section::finish() {
  for (const auto& [key, node] : table_) {
    if (read_.find(key.str()) == read_.end()) {
      error_node(node, key.str(), "unknown key");
      return;
    }
  }
}

toml::table parse_text(std::string_view text, const std::string& path, ErrorSink& errors) {
  std::int64_t line = 0;
  std::string problem;
  if (!check_toml_text(text, line, problem)) {
    errors.report(line, "(syntax)", problem);
    return {};
  }
  toml::parse_result result = toml::parse(text, std::string_view{path});
  if (!result) {
    const auto& err = result.error();
    errors.report(static_cast<std::int64_t>(err.source().begin.line), "(syntax)",
                  err.description());
    return {};
  }
  return std::move(result).table();
}

toml::table parse_file(const std::string& path, ErrorSink& errors) {
  std::string text, problem;
  if (!read_text_file(path, kMaxTomlBytes, text, problem)) {
    errors.report(0, "(file)", problem);
    return {};
  }
  return parse_text(text, path, errors);
}

}  // namespace aca::config
