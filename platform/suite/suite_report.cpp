#include "platform/suite/suite_report.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace aca::suite {
namespace {

// A separation of "nobody" (kNoSeparation) leaves the minimum alone; overlaps (negative) count.
void take_min_separation(double value, double* minimum) {
  if (value == report::RunReport::kNoSeparation) return;
  *minimum = *minimum == report::RunReport::kNoSeparation ? value : std::min(*minimum, value);
}

// Mean and minimum of the runs' throughput ratios, those not known left out.
void take_throughput(const std::vector<SuiteRunRecord>& runs, SuiteTotals* t) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const SuiteRunRecord& r : runs) {
    if (r.throughput_ratio == report::RunReport::kNoThroughput) continue;
    sum += r.throughput_ratio;
    t->throughput_ratio_min =
        n == 0 ? r.throughput_ratio : std::min(t->throughput_ratio_min, r.throughput_ratio);
    ++n;
  }
  if (n > 0) t->throughput_ratio_mean = sum / static_cast<double>(n);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string shard_text(const Shard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

void write_totals(report::JsonWriter& json, const SuiteTotals& t) {
  json.integer("with_fault", static_cast<std::int64_t>(t.with_fault))
      .integer("ended_in_fault", static_cast<std::int64_t>(t.ended_in_fault))
      .integer("following_errors", static_cast<std::int64_t>(t.following_errors))
      .integer("cycles", static_cast<std::int64_t>(t.cycles))
      .integer("heap_allocations_in_loop", static_cast<std::int64_t>(t.allocations))
      .number("ee_path_error_max_mm", t.max_path_error_mm)
      .number("path_cycles", t.path_cycles)
      .number("avoidance_time_s", t.avoidance_time_s)
      .integer("avoidance_number", t.avoidance_number)
      .number("increased_route_mm", t.increased_route_mm)
      .number("min_separation_m", t.min_separation_m)
      .number("true_min_separation_m", t.true_min_separation_m)
      .number("time_under_dmin_s", t.time_under_dmin_s)
      .integer("contacts", t.contacts)
      .integer("robot_caused_violations", t.robot_caused)
      .integer("human_caused_violations", t.human_caused)
      .integer("braking_violations", t.braking)
      .integer("runs_with_robot_caused_violations",
               static_cast<std::int64_t>(t.runs_robot_violation))
      .number("throughput_ratio_mean", t.throughput_ratio_mean)
      .number("throughput_ratio_min", t.throughput_ratio_min)
      .number("mode_changes_per_min_max", t.mode_changes_per_min_max);
}

// The runs of each situation, by its name (in name order, so the report is the same however
// it was run): the suite's figures split by what the people did.
std::map<std::string, std::vector<SuiteRunRecord>> runs_by_situation(
    const std::vector<SuiteRunRecord>& runs) {
  std::map<std::string, std::vector<SuiteRunRecord>> split;
  for (const SuiteRunRecord& r : runs) split[r.situation].push_back(r);
  return split;
}

void write_by_situation(report::JsonWriter& json, const std::vector<SuiteRunRecord>& runs) {
  json.begin_object("by_situation");
  for (const auto& [situation, subset] : runs_by_situation(runs)) {
    const SuiteTotals t = compute_totals(subset);
    json.begin_object(situation.c_str())
        .integer("runs", static_cast<std::int64_t>(subset.size()))
        .integer("robot_caused_violations", t.robot_caused)
        .integer("runs_with_robot_caused_violations",
                 static_cast<std::int64_t>(t.runs_robot_violation))
        .integer("braking_violations", t.braking)
        .integer("human_caused_violations", t.human_caused)
        .number("true_min_separation_m", t.true_min_separation_m)
        .number("throughput_ratio_mean", t.throughput_ratio_mean)
        .number("throughput_ratio_min", t.throughput_ratio_min)
        .end_object();
  }
  json.end_object();
}

void write_timing(report::JsonWriter& json, const SuiteReport& r, const SuiteTotals& t) {
  const double minutes = r.timing.wall_time_s / 60.0;
  json.begin_object("timing")
      .number("wall_time_s", r.timing.wall_time_s)
      .integer("jobs", static_cast<std::int64_t>(r.timing.jobs))
      .number("runs_per_minute", minutes > 0 ? static_cast<double>(r.runs.size()) / minutes : 0)
      .number("realtime_factor_min", t.realtime_factor_min)
      .number("realtime_factor_median", t.realtime_factor_median)
      .end_object();
}

bool fail(SuiteReportLoad* load, const std::string& where, const std::string& what) {
  load->ok = false;
  load->error = where + ": " + what;
  return false;
}

template <class T>
bool read_value(const nlohmann::json& j, const char* key, T* out) {
  const auto it = j.find(key);
  if (it == j.end()) return false;
  if constexpr (std::is_same_v<T, std::string>) {
    if (!it->is_string()) return false;
  } else {
    if (!it->is_number_unsigned()) return false;
  }
  *out = it->get<T>();
  return true;
}

bool read_header(const nlohmann::json& j, const std::string& path, SuiteReportLoad* load) {
  SuiteReport& r = load->report;
  std::string shard;
  const char* missing = !read_value(j, "scenarios", &r.suite.scenarios) ? "scenarios"
                        : !read_value(j, "seed", &r.suite.seed)         ? "seed"
                        : !read_value(j, "strategy", &r.suite.strategy) ? "strategy"
                        : !read_value(j, "camera", &r.suite.camera)     ? "camera"
                        : !read_value(j, "config", &r.suite.config)     ? "config"
                        : !read_value(j, "shard", &shard)               ? "shard"
                                                                        : nullptr;
  if (missing != nullptr) return fail(load, path + ": " + missing, "missing or of the wrong type");
  std::string error;
  if (!parse_shard(shard, &r.shard, &error)) return fail(load, path + ": shard", error);
  const auto timing = j.find("timing");
  if (timing != j.end() && timing->is_object()) {
    r.timing.wall_time_s = timing->value("wall_time_s", 0.0);
    r.timing.jobs = timing->value("jobs", std::uint64_t{1});
  }
  return true;
}

bool read_runs(const nlohmann::json& j, const std::string& path, SuiteReportLoad* load) {
  const auto runs = j.find("runs");
  if (runs == j.end() || !runs->is_array()) return fail(load, path + ": runs", "missing");
  SuiteReport& r = load->report;
  for (std::size_t i = 0; i < runs->size(); ++i) {
    SuiteRunRecord rec;
    std::string error;
    if (!read_record((*runs)[i], &rec, &error)) {
      return fail(load, path + ": runs[" + std::to_string(i) + "]", error);
    }
    const bool in_suite =
        rec.index >= 0 && static_cast<std::uint64_t>(rec.index) < r.suite.scenarios;
    if (!in_suite || !r.shard.holds(static_cast<std::uint64_t>(rec.index))) {
      return fail(load, path + ": runs[" + std::to_string(i) + "]: index",
                  std::to_string(rec.index) + " is not a run of shard " + shard_text(r.shard) +
                      " of a suite of " + std::to_string(r.suite.scenarios));
    }
    r.runs.push_back(rec);
  }
  return true;
}

}  // namespace

bool parse_shard(const std::string& text, Shard* shard, std::string* error) {
  unsigned long long i = 0, m = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%llu/%llu%c", &i, &m, &tail) != 2 || text[0] == '-' || i < 1 ||
      i > m) {
    *error = "'" + text + "' is not I/M with 1 <= I <= M";
    return false;
  }
  *shard = Shard{i, m};
  return true;
}

SuiteTotals compute_totals(const std::vector<SuiteRunRecord>& runs) {
  SuiteTotals t;
  std::vector<double> realtime;
  for (const SuiteRunRecord& r : runs) {
    t.allocations += r.heap_allocations_in_loop;
    t.cycles += r.cycles;
    t.with_fault += r.has_fault() ? 1 : 0;
    t.ended_in_fault += r.final_state == "FAULT" ? 1 : 0;
    if (!r.has_fault()) {
      t.max_path_error_mm = std::max(t.max_path_error_mm, r.ee_path_error_max_mm);
      t.following_errors += r.stop_reason == "following_error" ? 1 : 0;
    }
    t.path_cycles += r.path_cycles;
    t.avoidance_time_s += r.avoidance_time_s;
    t.avoidance_number += r.avoidance_number;
    t.increased_route_mm += r.increased_route_mm;
    t.time_under_dmin_s += r.time_under_dmin_s;
    t.contacts += r.contacts;
    t.robot_caused += r.robot_caused_violations;
    t.human_caused += r.human_caused_violations;
    t.braking += r.braking_violations;
    t.runs_robot_violation += r.robot_caused_violations > 0 ? 1 : 0;
    take_min_separation(r.min_separation_m, &t.min_separation_m);
    take_min_separation(r.true_min_separation_m, &t.true_min_separation_m);
    t.mode_changes_per_min_max = std::max(t.mode_changes_per_min_max, r.mode_changes_per_min);
    realtime.push_back(r.realtime_factor);
  }
  take_throughput(runs, &t);
  t.realtime_factor_min =
      realtime.empty() ? 0 : *std::min_element(realtime.begin(), realtime.end());
  t.realtime_factor_median = median(realtime);
  return t;
}

std::string to_json(const SuiteReport& r) {
  const SuiteTotals t = compute_totals(r.runs);
  report::JsonWriter json;
  json.begin_object()
      .integer("scenarios", static_cast<std::int64_t>(r.suite.scenarios))
      .integer("seed", static_cast<std::int64_t>(r.suite.seed))
      .text("strategy", r.suite.strategy)
      .text("camera", r.suite.camera)
      .text("config", r.suite.config)
      .text("shard", shard_text(r.shard))
      .integer("runs_in_report", static_cast<std::int64_t>(r.runs.size()));
  write_totals(json, t);
  write_by_situation(json, r.runs);
  write_timing(json, r, t);
  json.begin_array("runs");
  for (const SuiteRunRecord& rec : r.runs) write_record(json, rec);
  json.end_array().end_object();
  return json.str() + "\n";
}

bool write_suite_report(const std::string& path, const SuiteReport& report, std::string* error) {
  std::ofstream out(path);
  out << to_json(report);
  if (out.good()) return true;
  *error = path + ": cannot write the suite report";
  return false;
}

SuiteReportLoad read_suite_report(const std::string& path) {
  SuiteReportLoad load;
  std::ifstream in(path);
  if (!in) {
    fail(&load, path, "cannot open the suite report");
    return load;
  }
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    fail(&load, path, "not a JSON object (a suite report of aca sim --suite --report)");
    return load;
  }
  if (read_header(j, path, &load) && read_runs(j, path, &load)) load.ok = true;
  return load;
}

SuiteReportLoad merge_shards(const std::vector<SuiteReport>& shards,
                             const std::vector<std::string>& paths) {
  SuiteReportLoad load;
  if (shards.empty()) {
    fail(&load, "aca suite-merge", "no shard reports");
    return load;
  }
  SuiteReport& merged = load.report;
  merged.suite = shards[0].suite;
  merged.timing = SuiteTiming{0.0, 0};
  const std::uint64_t m = shards[0].shard.count;
  std::set<std::uint64_t> shards_seen;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SuiteReport& s = shards[i];
    if (!(s.suite == merged.suite)) {
      fail(&load, paths[i],
           "another suite than " + paths[0] +
               " (scenarios, seed, strategy, "
               "camera or config differ)");
      return load;
    }
    if (s.shard.count != m || !shards_seen.insert(s.shard.index).second) {
      fail(&load, paths[i] + ": shard",
           shard_text(s.shard) + " is not a new shard of " + std::to_string(m));
      return load;
    }
    merged.runs.insert(merged.runs.end(), s.runs.begin(), s.runs.end());
    merged.timing.wall_time_s = std::max(merged.timing.wall_time_s, s.timing.wall_time_s);
    merged.timing.jobs += s.timing.jobs;
  }
  if (shards_seen.size() != m) {
    fail(&load, "aca suite-merge",
         std::to_string(shards_seen.size()) + " of " + std::to_string(m) + " shards given");
    return load;
  }
  std::sort(merged.runs.begin(), merged.runs.end(),
            [](const SuiteRunRecord& a, const SuiteRunRecord& b) { return a.index < b.index; });
  for (std::size_t k = 0; k < merged.runs.size(); ++k) {
    if (merged.runs[k].index != static_cast<std::int64_t>(k)) {
      fail(&load, "aca suite-merge", "run " + std::to_string(k) + " is missing or repeated");
      return load;
    }
  }
  if (merged.runs.size() != merged.suite.scenarios) {
    fail(&load, "aca suite-merge",
         std::to_string(merged.runs.size()) + " of " + std::to_string(merged.suite.scenarios) +
             " runs in the shards");
    return load;
  }
  load.ok = true;
  return load;
}

void print_suite_summary(std::FILE* out, const SuiteReport& r) {
  const SuiteTotals t = compute_totals(r.runs);
  std::fprintf(
      out,
      "suite: %llu scenarios (seed %llu, %s, camera %s%s%s), %llu with a fault (%llu ended in "
      "FAULT), %llu cycles, heap allocations in loop %llu\n"
      "safety: robot-caused cycles under D_HR_min %lld (in %llu runs), human-caused %lld, "
      "braking %lld, contact cycles %lld, true min separation %.3f m, following errors without "
      "a fault %llu\n",
      static_cast<unsigned long long>(r.runs.size()), static_cast<unsigned long long>(r.suite.seed),
      r.suite.strategy.c_str(), r.suite.camera.c_str(), r.shard.whole() ? "" : ", shard ",
      r.shard.whole() ? "" : shard_text(r.shard).c_str(),
      static_cast<unsigned long long>(t.with_fault),
      static_cast<unsigned long long>(t.ended_in_fault), static_cast<unsigned long long>(t.cycles),
      static_cast<unsigned long long>(t.allocations), static_cast<long long>(t.robot_caused),
      static_cast<unsigned long long>(t.runs_robot_violation),
      static_cast<long long>(t.human_caused), static_cast<long long>(t.braking),
      static_cast<long long>(t.contacts), t.true_min_separation_m,
      static_cast<unsigned long long>(t.following_errors));
  std::fprintf(out,
               "production: throughput ratio mean %.3f min %.3f (1 = an empty cell), action "
               "changes per minute at most %.1f\n",
               t.throughput_ratio_mean, t.throughput_ratio_min, t.mode_changes_per_min_max);
  for (const auto& [situation, subset] : runs_by_situation(r.runs)) {
    const SuiteTotals s = compute_totals(subset);
    std::fprintf(out,
                 "  %-16s %4zu runs: robot-caused %5lld (in %3llu runs), braking %5lld, "
                 "throughput mean %.3f min %.3f\n",
                 situation.c_str(), subset.size(), static_cast<long long>(s.robot_caused),
                 static_cast<unsigned long long>(s.runs_robot_violation),
                 static_cast<long long>(s.braking), s.throughput_ratio_mean,
                 s.throughput_ratio_min);
  }
  const double minutes = r.timing.wall_time_s / 60.0;
  std::fprintf(out,
               "timing: wall %.1f s with %llu worker process(es), %.1f runs per minute, "
               "real-time factor min %.1fx median %.1fx\n",
               r.timing.wall_time_s, static_cast<unsigned long long>(r.timing.jobs),
               minutes > 0 ? static_cast<double>(r.runs.size()) / minutes : 0.0,
               t.realtime_factor_min, t.realtime_factor_median);
}

}  // namespace aca::suite
