#include "platform/commission/commissioning_record.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "platform/config/text_file.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::commission {
namespace {

std::string quoted(const std::string& text) {
  std::ostringstream out;
  out << toml::value<std::string>(text);
  return out.str();
}

// The measured values as TOML text again (a round trip keeps what was written).
std::vector<std::pair<std::string, std::string>> measured_of(const toml::table* table) {
  std::vector<std::pair<std::string, std::string>> out;
  if (table == nullptr) return out;
  for (const auto& [key, node] : *table) {
    std::ostringstream text;
    node.visit([&](const auto& v) { text << v; });
    out.emplace_back(std::string(key.str()), text.str());
  }
  return out;
}

void read_step(config::Section& steps, const toml::table& raw, std::string_view name,
               Record& record) {
  if (!steps.has(name)) return;
  config::Section s = steps.sub(name);
  StepResult r;
  r.name = std::string(name);
  s.boolean("passed", r.passed);
  s.text("time_utc", r.time_utc, true);
  s.text("message", r.message);
  s.sub("measured");  // the integrator's values: any keys (not checked, kept as text)
  s.finish();
  const toml::table* steps_table = raw.get_as<toml::table>("steps");
  const toml::table* step =
      steps_table != nullptr ? steps_table->get_as<toml::table>(name) : nullptr;
  const toml::node* measured = step != nullptr ? step->get("measured") : nullptr;
  if (measured != nullptr && !measured->is_table()) s.error_at("measured", "must be a table");
  r.measured = measured_of(measured != nullptr ? measured->as_table() : nullptr);
  record.put(std::move(r));
}

}  // namespace

const StepResult* Record::step(std::string_view name) const {
  for (const StepResult& s : steps) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void Record::put(StepResult result) {
  for (StepResult& s : steps) {
    if (s.name == result.name) {
      s = std::move(result);
      return;
    }
  }
  steps.push_back(std::move(result));
}

// FNV-1a: not a defence against a forger (whoever can edit the config can rewrite the record),
// a fingerprint that any edit of the file changes.
std::string config_file_hash(const std::string& path, std::string& error) {
  std::string text;
  if (!config::read_text_file(path, config::kMaxTomlBytes, text, error)) return "";
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  char out[32];
  std::snprintf(out, sizeof out, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return out;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char out[32];
  std::strftime(out, sizeof out, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return out;
}

bool write_record(const std::string& path, const Record& record, std::string& error) {
  std::ostringstream out;
  out << "# aca commissioning record (docs/commissioning.md): written by `aca commission`, read\n"
         "# by `aca run` before it allows full speed. Edit the config, and it no longer counts.\n"
      << "format = " << kRecordFormat << "\n"
      << "aca_version = " << quoted(record.aca_version) << "\n"
      << "config_file = " << quoted(record.config_file) << "\n"
      << "config_hash = " << quoted(record.config_hash) << "\n"
      << "written_utc = " << quoted(record.written_utc) << "\n";
  for (const std::string_view name : kStepNames) {
    const StepResult* s = record.step(name);
    if (s == nullptr) continue;
    out << "\n[steps." << name << "]\npassed = " << (s->passed ? "true" : "false")
        << "\ntime_utc = " << quoted(s->time_utc) << "\nmessage = " << quoted(s->message) << "\n";
    if (s->measured.empty()) continue;
    out << "\n[steps." << name << ".measured]\n";
    for (const auto& [key, value] : s->measured) out << key << " = " << value << "\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::trunc);
    file << out.str();
    if (!file.flush()) {
      error = path + ": cannot write the record";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = path + ": cannot write the record: " + ec.message();
    return false;
  }
  return true;
}

bool read_record(const std::string& path, Record& record, std::string& error) {
  record = Record{};
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  if (!errors.ok()) {
    error = errors.message();
    return false;
  }
  config::Section root(errors, table, "");
  std::int64_t format = 0;
  root.integer("format", format, kRecordFormat, kRecordFormat, true);
  root.text("aca_version", record.aca_version, true);
  root.text("config_file", record.config_file, true);
  root.text("config_hash", record.config_hash, true);
  root.text("written_utc", record.written_utc, true);
  config::Section steps = root.sub("steps");
  if (errors.ok() && table.contains("steps") && !table.get("steps")->is_table())
    root.error_at("steps", "must be a table of steps");
  if (errors.ok()) {
    for (const std::string_view name : kStepNames) read_step(steps, table, name, record);
  }
  steps.finish();
  root.finish();
  error = errors.message();
  return errors.ok();
}

bool commissioning_required(const Config& config) {
  return config.commissioning.required || config.drives.bus.backend == CanBackend::kSocketCan;
}

RecordCheck check_record(const Config& config, const std::string& config_path) {
  const std::string path(config.commissioning.record.data());
  if (path.empty()) return {false, "no commissioning record ([commissioning] record is \"\")"};
  if (!std::filesystem::exists(path)) return {false, path + ": no commissioning record"};
  Record record;
  std::string error;
  if (!read_record(path, record, error)) return {false, error + " (treated as no record)"};
  const std::string hash = config_file_hash(config_path, error);
  if (hash.empty()) return {false, error};
  if (record.config_hash != hash) {
    return {false, path + ": recorded for another config (" + record.config_hash + ", " +
                       config_path + " is " + hash + "): the config changed since commissioning"};
  }
  for (const std::string_view name : kStepNames) {
    const StepResult* s = record.step(name);
    if (s == nullptr) return {false, path + ": step " + std::string(name) + " not run"};
    if (!s->passed) {
      return {false, path + ": step " + std::string(name) + " failed: " + s->message};
    }
  }
  return {true, ""};
}

}  // namespace aca::commission
