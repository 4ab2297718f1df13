#pragma once
// One run of a randomised suite, as the suite keeps it: which scenario it was, how it ended, and
// the figures the suite adds up. The same JSON object carries a run from the worker process that
// ran it to the suite, into the suite report's "runs", and out of a shard report again for
// `aca suite-merge`. Its numbers are written exactly (shortest round trip), so a merged suite adds
// up the same doubles as the suite run on one machine, and its totals are the same.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "platform/report/json_writer.hpp"
#include "platform/report/run_report.hpp"
#include "platform/sim/scenario.hpp"

namespace aca::suite {

struct SuiteRunRecord {
  std::int64_t index = 0;  // k of the suite: the scenario is random_scenario(config, seed, k)
  std::string name;
  std::string situation = "-";  // what its people do (sim::Situation); "-": not a suite's
  std::int64_t people = 0;
  std::string fault = "-";  // the first injected fault's kind; "-": none
  std::string final_state;
  std::string stop_reason;           // empty: never stopped
  std::uint64_t telemetry_hash = 0;  // the run's trace: equal hashes, bit-identical runs
  std::uint64_t cycles = 0;
  std::uint64_t heap_allocations_in_loop = 0;
  double path_cycles = 0;
  double ee_path_error_max_mm = 0;
  double avoidance_time_s = 0;
  std::int64_t avoidance_number = 0;
  double increased_route_mm = 0;
  double min_separation_m = report::RunReport::kNoSeparation;
  double true_min_separation_m = report::RunReport::kNoSeparation;
  double time_under_dmin_s = 0;
  std::int64_t contacts = 0;
  std::int64_t robot_caused_violations = 0;
  std::int64_t human_caused_violations = 0;
  std::int64_t braking_violations = 0;
  double throughput_ratio = report::RunReport::kNoThroughput;
  double mode_changes_per_min = 0;
  // How fast this machine ran it: written under "timing", which is all that two reports of the
  // same suite may differ in.
  double wall_time_s = 0;
  double realtime_factor = 0;

  bool has_fault() const { return fault != "-"; }
};

SuiteRunRecord make_record(std::int64_t index, const sim::Scenario& scenario,
                           const report::RunReport& report);

// Writes the record as one JSON object (into an array, or alone: key empty).
void write_record(report::JsonWriter& json, const SuiteRunRecord& record);
// Reads what write_record wrote. False, with *error naming the key, on anything else.
bool read_record(const nlohmann::json& object, SuiteRunRecord* record, std::string* error);

// The line the suite prints for the run (the same whether run in a suite or alone).
std::string run_line(const SuiteRunRecord& record);

}  // namespace aca::suite
