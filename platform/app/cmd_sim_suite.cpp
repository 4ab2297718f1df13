// aca sim --suite N --seed S: N randomised scenarios, one line each, and the aggregate.
#include <algorithm>
#include <cstdio>
#include <fstream>

#include "platform/app/commands.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "platform/sim/sim_runner.hpp"

namespace aca::app {

int run_suite(const Config& config, std::uint64_t count, std::uint64_t seed,
              const std::string& report_path) {
  std::uint64_t allocations = 0, faulted = 0, stopped_by_fault = 0, cycles = 0;
  double min_realtime = 1e30, max_path_error_mm = 0, path_cycles = 0;
  for (std::uint64_t k = 0; k < count; ++k) {
    const sim::Scenario scenario = sim::random_scenario(config, seed, static_cast<int>(k));
    const sim::SimRun run = sim::run_scenario(config, scenario, {});
    if (!run.ok) {
      std::fprintf(stderr, "aca sim: %s: %s\n", scenario.name.c_str(), run.error.c_str());
      return 1;
    }
    const report::RunReport& r = run.report;
    allocations += r.heap_allocations_in_loop;
    cycles += r.cycles;
    faulted += scenario.faults.empty() ? 0 : 1;
    stopped_by_fault += r.final_state == "FAULT" ? 1 : 0;
    min_realtime = std::min(min_realtime, r.realtime_factor);
    if (scenario.faults.empty())
      max_path_error_mm = std::max(max_path_error_mm, r.ee_path_error_max_mm);
    path_cycles += r.path_cycles;
    std::printf("%-14s people %zu fault %-15s final %-9s reason %-16s path cycles %4.1f\n",
                scenario.name.c_str(), scenario.scripted_humans.size(),
                scenario.faults.empty() ? "-" : sim::to_string(scenario.faults[0].kind),
                r.final_state.c_str(), r.stop_reason.empty() ? "-" : r.stop_reason.c_str(),
                r.path_cycles);
  }
  std::printf(
      "suite: %llu scenarios (seed %llu), %llu with a fault (%llu ended in FAULT), "
      "%llu cycles, heap allocations in loop %llu, slowest %.0fx real time\n",
      static_cast<unsigned long long>(count), static_cast<unsigned long long>(seed),
      static_cast<unsigned long long>(faulted), static_cast<unsigned long long>(stopped_by_fault),
      static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(allocations),
      min_realtime);
  if (!report_path.empty()) {
    report::JsonWriter json;
    json.begin_object()
        .integer("scenarios", static_cast<std::int64_t>(count))
        .integer("seed", static_cast<std::int64_t>(seed))
        .integer("with_fault", static_cast<std::int64_t>(faulted))
        .integer("ended_in_fault", static_cast<std::int64_t>(stopped_by_fault))
        .integer("cycles", static_cast<std::int64_t>(cycles))
        .integer("heap_allocations_in_loop", static_cast<std::int64_t>(allocations))
        .number("realtime_factor_min", min_realtime)
        .number("ee_path_error_max_mm", max_path_error_mm)
        .number("path_cycles", path_cycles)
        .end_object();
    std::ofstream(report_path) << json.str() << "\n";
  }
  return 0;
}

}  // namespace aca::app
