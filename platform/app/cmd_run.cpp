// aca run: the controller itself, in real time, with the backends the config names.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/box/box_runner.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/paced_cell.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca run --config FILE [--dry-run] [--duration S] [--no-rt] [--report FILE.json]\n"
    "               [--telemetry FILE.csv] [--scenario FILE]\n"
    "  --scenario: the simulated cell's people and faults (simulated backends only)\n";

}  // namespace

int cmd_run(int argc, char** argv) {
  Args args(argc, argv, {"config", "duration", "report", "telemetry", "scenario"},
            {"dry-run", "no-rt"});
  if (!args.ok() || !args.has("config")) {
    std::fprintf(stderr, "aca run: %s\n%s",
                 args.ok() ? "--config is required" : args.error().c_str(), kUsage);
    return 2;
  }
  const config::LoadResult config = config::load_config(args.get("config"));
  if (!config.config) {
    std::fprintf(stderr, "%s\n", config.error.c_str());
    return 2;
  }
  box::BoxOptions options;
  options.dry_run = args.has("dry-run");
  options.use_rt = !args.has("no-rt");
  options.telemetry_csv = args.get("telemetry");
  sim::ScenarioLoad scenario;
  if (args.has("scenario")) {
    scenario = sim::load_scenario(args.get("scenario"));
    if (!scenario.ok) {
      std::fprintf(stderr, "%s\n", scenario.error.c_str());
      return 2;
    }
  }
  options.cell = sim::paced_cell_for(*config.config, scenario.ok ? &scenario.scenario : nullptr);
  if (args.has("duration")) {
    char* end = nullptr;
    options.duration_s = std::strtod(args.get("duration").c_str(), &end);
    if (*end != '\0' || !(options.duration_s > 0)) {
      std::fprintf(stderr, "aca run: --duration: not a positive number of seconds\n");
      return 2;
    }
  }
  const box::BoxRun run = box::run_realtime(*config.config, options);
  if (!run.rt.refused.empty()) std::fprintf(stderr, "aca run: %s", run.rt.refused.c_str());
  if (!run.ok) {
    std::fprintf(stderr, "aca run: %s\n", run.error.c_str());
    return 1;
  }
  report::print_summary(stdout, run.report);
  std::printf("wake-up latency us: p50 %.0f  p99 %.0f  max %.0f, missed wake-ups %llu\n",
              run.report.wake_latency.p50_us, run.report.wake_latency.p99_us,
              run.report.wake_latency.max_us, static_cast<unsigned long long>(run.missed_wakeups));
  if (run.perception != nullptr) {
    const report::LatencySummary f = report::summarize(run.perception->frame_time());
    std::printf(
        "perception thread: %llu frames, person in %llu; ms per frame: p50 %.2f  p99 %.2f"
        "  max %.2f\n",
        static_cast<unsigned long long>(run.perception->frames()),
        static_cast<unsigned long long>(run.perception->frames_with_person()), f.p50_us / 1e3,
        f.p99_us / 1e3, f.max_us / 1e3);
  }
  if (args.has("report")) {
    report::JsonWriter json;
    json.begin_object().text("config", args.get("config")).boolean("dry_run", options.dry_run);
    json.boolean("sched_fifo", run.rt.fifo_scheduled)
        .boolean("memory_locked", run.rt.memory_locked)
        .boolean("cpu_pinned", run.rt.cpu_pinned)
        .integer("missed_wakeups", static_cast<std::int64_t>(run.missed_wakeups));
    if (run.perception != nullptr) {
      json.integer("perception_frames", static_cast<std::int64_t>(run.perception->frames()))
          .integer("perception_frames_with_person",
                   static_cast<std::int64_t>(run.perception->frames_with_person()));
      report::write_latency(json, "perception_frame_us",
                            report::summarize(run.perception->frame_time()));
    }
    report::write_fields(json, run.report);
    json.end_object();
    std::ofstream(args.get("report")) << json.str() << "\n";
  }
  return 0;
}

}  // namespace aca::app
