#include "platform/suite/suite_record.hpp"

#include <cinttypes>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <type_traits>

namespace aca::suite {
namespace {

std::string hex64(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

// One field of a record: its value if present and of the right type, or false and the key.
class FieldReader {
 public:
  FieldReader(const nlohmann::json& object, std::string* error) : object_(object), error_(error) {}

  bool text(const char* key, std::string* out) {
    const nlohmann::json* v = find(key);
    if (v == nullptr || !v->is_string()) return fail(key, "a string");
    *out = v->get<std::string>();
    return true;
  }
  bool real(const char* key, double* out) {
    const nlohmann::json* v = find(key);
    if (v != nullptr && v->is_null()) {  // the writer's NaN/Inf
      *out = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    if (v == nullptr || !v->is_number()) return fail(key, "a number");
    *out = v->get<double>();
    return true;
  }
  template <class Int>
  bool integer(const char* key, Int* out) {
    const nlohmann::json* v = find(key);
    const bool fits = v != nullptr &&
                      (std::is_unsigned_v<Int> ? v->is_number_unsigned() : v->is_number_integer());
    if (!fits) return fail(key, std::is_unsigned_v<Int> ? "a non-negative integer" : "an integer");
    *out = v->get<Int>();
    return true;
  }
  bool hex(const char* key, std::uint64_t* out) {
    std::string s;
    if (!text(key, &s)) return false;
    char* end = nullptr;
    *out = std::strtoull(s.c_str(), &end, 16);
    return *end == '\0' && s.size() == 18 ? true : fail(key, "a 64-bit hex number (0x...)");
  }
  FieldReader in(const char* key) {
    const nlohmann::json* v = find(key);
    if (v == nullptr || !v->is_object()) fail(key, "an object");
    return FieldReader(v != nullptr && v->is_object() ? *v : kEmpty, error_);
  }

 private:
  const nlohmann::json* find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  bool fail(const char* key, const char* what) {
    if (error_->empty()) *error_ = std::string(key) + ": missing or not " + what;
    return false;
  }
  static inline const nlohmann::json kEmpty = nlohmann::json::object();
  const nlohmann::json& object_;
  std::string* error_;
};

}  // namespace

SuiteRunRecord make_record(std::int64_t index, const sim::Scenario& scenario,
                           const report::RunReport& r) {
  SuiteRunRecord rec;
  rec.index = index;
  rec.name = scenario.name;
  rec.situation = scenario.situation.empty() ? "-" : scenario.situation;
  rec.people = static_cast<std::int64_t>(scenario.scripted_humans.size());
  rec.fault = scenario.faults.empty() ? "-" : sim::to_string(scenario.faults[0].kind);
  rec.final_state = r.final_state;
  rec.stop_reason = r.stop_reason;
  rec.telemetry_hash = r.telemetry_hash;
  rec.cycles = r.cycles;
  rec.heap_allocations_in_loop = r.heap_allocations_in_loop;
  rec.path_cycles = r.path_cycles;
  rec.ee_path_error_max_mm = r.ee_path_error_max_mm;
  rec.avoidance_time_s = r.avoidance_time_s;
  rec.avoidance_number = r.avoidance_number;
  rec.increased_route_mm = r.increased_route_mm;
  rec.min_separation_m = r.min_separation_m;
  rec.true_min_separation_m = r.true_min_separation_m;
  rec.time_under_dmin_s = r.time_under_dmin_s;
  rec.contacts = r.contacts;
  rec.robot_caused_violations = r.robot_caused_violations;
  rec.human_caused_violations = r.human_caused_violations;
  rec.braking_violations = r.braking_violations;
  rec.throughput_ratio = r.throughput_ratio;
  rec.mode_changes_per_min = r.mode_changes_per_min;
  rec.wall_time_s = r.wall_time_s;
  rec.realtime_factor = r.realtime_factor;
  return rec;
}

void write_record(report::JsonWriter& json, const SuiteRunRecord& r) {
  json.begin_object()
      .integer("index", r.index)
      .text("name", r.name)
      .text("situation", r.situation)
      .integer("people", r.people)
      .text("fault", r.fault)
      .text("final_state", r.final_state)
      .text("stop_reason", r.stop_reason)
      .text("telemetry_hash", hex64(r.telemetry_hash))
      .integer("cycles", static_cast<std::int64_t>(r.cycles))
      .integer("heap_allocations_in_loop", static_cast<std::int64_t>(r.heap_allocations_in_loop))
      .exact("path_cycles", r.path_cycles)
      .exact("ee_path_error_max_mm", r.ee_path_error_max_mm)
      .exact("avoidance_time_s", r.avoidance_time_s)
      .integer("avoidance_number", r.avoidance_number)
      .exact("increased_route_mm", r.increased_route_mm)
      .exact("min_separation_m", r.min_separation_m)
      .exact("true_min_separation_m", r.true_min_separation_m)
      .exact("time_under_dmin_s", r.time_under_dmin_s)
      .integer("contacts", r.contacts)
      .integer("robot_caused_violations", r.robot_caused_violations)
      .integer("human_caused_violations", r.human_caused_violations)
      .integer("braking_violations", r.braking_violations)
      .exact("throughput_ratio", r.throughput_ratio)
      .exact("mode_changes_per_min", r.mode_changes_per_min)
      .begin_object("timing")
      .exact("wall_time_s", r.wall_time_s)
      .exact("realtime_factor", r.realtime_factor)
      .end_object()
      .end_object();
}

bool read_record(const nlohmann::json& object, SuiteRunRecord* r, std::string* error) {
  if (!object.is_object()) {
    *error = "run: not an object";
    return false;
  }
  FieldReader f(object, error);
  FieldReader timing = f.in("timing");
  return f.integer("index", &r->index) && f.text("name", &r->name) &&
         f.text("situation", &r->situation) && f.integer("people", &r->people) &&
         f.text("fault", &r->fault) && f.text("final_state", &r->final_state) &&
         f.text("stop_reason", &r->stop_reason) && f.hex("telemetry_hash", &r->telemetry_hash) &&
         f.integer("cycles", &r->cycles) &&
         f.integer("heap_allocations_in_loop", &r->heap_allocations_in_loop) &&
         f.real("path_cycles", &r->path_cycles) &&
         f.real("ee_path_error_max_mm", &r->ee_path_error_max_mm) &&
         f.real("avoidance_time_s", &r->avoidance_time_s) &&
         f.integer("avoidance_number", &r->avoidance_number) &&
         f.real("increased_route_mm", &r->increased_route_mm) &&
         f.real("min_separation_m", &r->min_separation_m) &&
         f.real("true_min_separation_m", &r->true_min_separation_m) &&
         f.real("time_under_dmin_s", &r->time_under_dmin_s) &&
         f.integer("contacts", &r->contacts) &&
         f.integer("robot_caused_violations", &r->robot_caused_violations) &&
         f.integer("human_caused_violations", &r->human_caused_violations) &&
         f.integer("braking_violations", &r->braking_violations) &&
         f.real("throughput_ratio", &r->throughput_ratio) &&
         f.real("mode_changes_per_min", &r->mode_changes_per_min) &&
         timing.real("wall_time_s", &r->wall_time_s) &&
         timing.real("realtime_factor", &r->realtime_factor) && error->empty();
}

std::string run_line(const SuiteRunRecord& r) {
  char line[360];
  std::snprintf(line, sizeof line,
                "%-14s %-16s people %lld fault %-15s final %-9s reason %-16s path cycles %4.1f "
                "min sep %6.3f robot-viol %4lld human-viol %4lld",
                r.name.c_str(), r.situation.c_str(), static_cast<long long>(r.people),
                r.fault.c_str(), r.final_state.c_str(),
                r.stop_reason.empty() ? "-" : r.stop_reason.c_str(), r.path_cycles,
                r.true_min_separation_m, static_cast<long long>(r.robot_caused_violations),
                static_cast<long long>(r.human_caused_violations));
  return line;
}

}  // namespace aca::suite
