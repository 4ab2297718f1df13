// aca sim --suite N --seed S: N randomised scenarios, one line each, and the aggregate: the
// report's Table 2 and safety fields summed (minima for the separations) over the suite, plus how
// many runs the arm itself closed in within D_HR_min and how many ended in a following error
// without an injected fault (issue 6's property).
#include <algorithm>
#include <cstdio>
#include <fstream>

#include "platform/app/commands.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "platform/sim/sim_runner.hpp"

namespace aca::app {
namespace {

struct SuiteTotals {
  std::uint64_t allocations = 0, faulted = 0, stopped_by_fault = 0, cycles = 0;
  std::uint64_t following_errors = 0;      // runs without an injected fault ending in one
  std::uint64_t runs_robot_violation = 0;  // runs with any robot-caused cycle under D_HR_min
  double min_realtime = 1e30, max_path_error_mm = 0, path_cycles = 0;
  double avoidance_time_s = 0, increased_route_mm = 0, time_under_dmin_s = 0;
  std::int64_t avoidance_number = 0, contacts = 0, robot_caused = 0, human_caused = 0;
  std::int64_t braking = 0;
  double min_separation_m = 1e9, true_min_separation_m = 1e9;

  void add(const sim::Scenario& scenario, const report::RunReport& r) {
    allocations += r.heap_allocations_in_loop;
    cycles += r.cycles;
    faulted += scenario.faults.empty() ? 0 : 1;
    stopped_by_fault += r.final_state == "FAULT" ? 1 : 0;
    min_realtime = std::min(min_realtime, r.realtime_factor);
    if (scenario.faults.empty()) {
      max_path_error_mm = std::max(max_path_error_mm, r.ee_path_error_max_mm);
      following_errors += r.stop_reason == "following_error" ? 1 : 0;
    }
    path_cycles += r.path_cycles;
    avoidance_time_s += r.avoidance_time_s;
    avoidance_number += r.avoidance_number;
    increased_route_mm += r.increased_route_mm;
    time_under_dmin_s += r.time_under_dmin_s;
    contacts += r.contacts;
    robot_caused += r.robot_caused_violations;
    human_caused += r.human_caused_violations;
    braking += r.braking_violations;
    runs_robot_violation += r.robot_caused_violations > 0 ? 1 : 0;
    // A negative separation is an overlap, and counts; only "nobody" is left out.
    if (r.min_separation_m != report::RunReport::kNoSeparation) {
      min_separation_m = std::min(min_separation_m, r.min_separation_m);
    }
    if (r.true_min_separation_m != report::RunReport::kNoSeparation) {
      true_min_separation_m = std::min(true_min_separation_m, r.true_min_separation_m);
    }
  }
};

double or_none(double v) {
  return v < 1e8 ? v : -1.0;
}

void write_suite_report(const std::string& path, std::uint64_t count, std::uint64_t seed,
                        Strategy strategy, const SuiteTotals& t) {
  report::JsonWriter json;
  json.begin_object()
      .integer("scenarios", static_cast<std::int64_t>(count))
      .integer("seed", static_cast<std::int64_t>(seed))
      .text("strategy", strategy == Strategy::kFlacco ? "flacco" : "expert")
      .integer("with_fault", static_cast<std::int64_t>(t.faulted))
      .integer("ended_in_fault", static_cast<std::int64_t>(t.stopped_by_fault))
      .integer("following_errors", static_cast<std::int64_t>(t.following_errors))
      .integer("cycles", static_cast<std::int64_t>(t.cycles))
      .integer("heap_allocations_in_loop", static_cast<std::int64_t>(t.allocations))
      .number("realtime_factor_min", t.min_realtime)
      .number("ee_path_error_max_mm", t.max_path_error_mm)
      .number("path_cycles", t.path_cycles)
      .number("avoidance_time_s", t.avoidance_time_s)
      .integer("avoidance_number", t.avoidance_number)
      .number("increased_route_mm", t.increased_route_mm)
      .number("min_separation_m", or_none(t.min_separation_m))
      .number("true_min_separation_m", or_none(t.true_min_separation_m))
      .number("time_under_dmin_s", t.time_under_dmin_s)
      .integer("contacts", t.contacts)
      .integer("robot_caused_violations", t.robot_caused)
      .integer("human_caused_violations", t.human_caused)
      .integer("braking_violations", t.braking)
      .integer("runs_with_robot_caused_violations",
               static_cast<std::int64_t>(t.runs_robot_violation))
      .end_object();
  std::ofstream(path) << json.str() << "\n";
}

}  // namespace

int run_suite(const Config& config, const SuiteRequest& request) {
  const std::uint64_t count = request.count, seed = request.seed;
  const std::string& report_path = request.report_path;
  SuiteTotals t;
  for (std::uint64_t k = 0; k < count; ++k) {
    if (request.only >= 0 && k != static_cast<std::uint64_t>(request.only)) continue;
    const sim::Scenario scenario = sim::random_scenario(config, seed, static_cast<int>(k));
    sim::SimOutputs outputs;
    if (request.only >= 0) outputs.telemetry_csv = request.telemetry_csv;
    const sim::SimRun run = sim::run_scenario(config, scenario, outputs);
    if (!run.ok) {
      std::fprintf(stderr, "aca sim: %s: %s\n", scenario.name.c_str(), run.error.c_str());
      return 1;
    }
    const report::RunReport& r = run.report;
    t.add(scenario, r);
    std::printf(
        "%-14s people %zu fault %-15s final %-9s reason %-16s path cycles %4.1f "
        "min sep %6.3f robot-viol %4lld human-viol %4lld\n",
        scenario.name.c_str(), scenario.scripted_humans.size(),
        scenario.faults.empty() ? "-" : sim::to_string(scenario.faults[0].kind),
        r.final_state.c_str(), r.stop_reason.empty() ? "-" : r.stop_reason.c_str(), r.path_cycles,
        r.true_min_separation_m, static_cast<long long>(r.robot_caused_violations),
        static_cast<long long>(r.human_caused_violations));
  }
  std::printf(
      "suite: %llu scenarios (seed %llu, %s), %llu with a fault (%llu ended in FAULT), "
      "%llu cycles, heap allocations in loop %llu, slowest %.0fx real time\n"
      "safety: robot-caused cycles under D_HR_min %lld (in %llu runs), human-caused %lld, "
      "braking %lld, contact cycles %lld, true min separation %.3f m, following errors without "
      "a fault %llu\n",
      static_cast<unsigned long long>(count), static_cast<unsigned long long>(seed),
      config.strategy == Strategy::kFlacco ? "flacco" : "expert",
      static_cast<unsigned long long>(t.faulted),
      static_cast<unsigned long long>(t.stopped_by_fault),
      static_cast<unsigned long long>(t.cycles), static_cast<unsigned long long>(t.allocations),
      t.min_realtime, static_cast<long long>(t.robot_caused),
      static_cast<unsigned long long>(t.runs_robot_violation),
      static_cast<long long>(t.human_caused), static_cast<long long>(t.braking),
      static_cast<long long>(t.contacts), or_none(t.true_min_separation_m),
      static_cast<unsigned long long>(t.following_errors));
  if (!report_path.empty()) write_suite_report(report_path, count, seed, config.strategy, t);
  return 0;
}

}  // namespace aca::app
