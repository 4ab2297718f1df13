// aca run: the controller itself, in real time, with the backends the config names.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/box/box_runner.hpp"
#include "platform/box/exit_status.hpp"
#include "platform/commission/commissioning_record.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/paced_cell.hpp"

namespace aca::app {
namespace {

// The exit codes are platform/box/exit_status.hpp's.
constexpr const char* kUsage =
    "usage: aca run --config FILE [--dry-run] [--duration S] [--no-rt] [--report FILE.json]\n"
    "               [--telemetry FILE.csv [--telemetry-max-mb N] [--telemetry-keep K]]\n"
    "               [--canlog FILE.log] [--scenario FILE]\n"
    "  --dry-run       boot the drives and run the loop, but never start: no drive is enabled\n"
    "  --duration S    stop after S seconds (default: run until SIGINT or SIGTERM)\n"
    "  --scenario FILE the simulated cell plays this scenario (default: an empty cell)\n"
    "  --canlog FILE   every CAN frame sent or received, candump -l format\n"
    "  --telemetry-max-mb N  the telemetry file rotates at N MB (default 64; 0: never) into\n"
    "                  FILE.1 ... FILE.K, --telemetry-keep K (default 4): 265 MB/h at 250 Hz\n"
    "A cell that needs commissioning ([commissioning] required, or SocketCAN drives) starts in\n"
    "reduced speed; without a valid record (aca commission) it stays there: full speed locked.\n"
    "The end (--duration, SIGINT, SIGTERM) is an orderly shutdown: the arm ramps to standstill\n"
    "and holds, the drives get CiA 402 shutdown then disable voltage, then NMT pre-operational.\n"
    "exit status:\n"
    "  0  clean stop: the arm stopped, the drives disabled\n"
    "  1  run-time failure: a device or a file could not be used\n"
    "  2  bad command line or config\n"
    "  3  FAULT (a drive, the bus, a boot or transition timeout), or the shutdown did not end\n"
    "  4  camera loss: stopped by camera_lost or camera_stalled\n"
    "  5  missed deadline: stopped by consecutive cycle overruns (deadline_missed)\n"
    "  6  invalid input: stopped by input the estimator cannot use (invalid_input)\n";
constexpr std::uint64_t kDefaultTelemetryMaxMb = 64;
constexpr std::uint64_t kDefaultTelemetryKeep = 4;

void write_report(const std::string& path, const Args& args, const box::BoxRun& run, bool dry_run,
                  const OperatorConfig& speed) {
  report::JsonWriter json;
  json.begin_object().text("config", args.get("config")).boolean("dry_run", dry_run);
  json.boolean("reduced_speed_at_start", speed.reduced_speed_at_start)
      .boolean("full_speed_locked", speed.full_speed_locked);
  json.boolean("sched_fifo", run.rt.fifo_scheduled)
      .boolean("memory_locked", run.rt.memory_locked)
      .boolean("cpu_pinned", run.rt.cpu_pinned)
      .integer("missed_wakeups", static_cast<std::int64_t>(run.missed_wakeups))
      .boolean("shutdown_complete", run.shutdown_complete)
      .integer("exit_status", box::exit_status(run.report, run.shutdown_complete));
  if (run.perception != nullptr) {
    json.integer("perception_frames", static_cast<std::int64_t>(run.perception->frames()))
        .integer("perception_frames_with_person",
                 static_cast<std::int64_t>(run.perception->frames_with_person()));
    report::write_latency(json, "perception_frame_us",
                          report::summarize(run.perception->frame_time()));
  }
  report::write_fields(json, run.report);
  json.end_object();
  std::ofstream(path) << json.str() << "\n";
}

void print_run(const box::BoxRun& run) {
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
}

// The speed mode the record allows (docs/commissioning.md): a cell that needs commissioning
// always starts in reduced speed (the first motion after a commissioning too), and without a
// valid record it may not leave it.
void apply_commissioning(Config& config, const std::string& config_path) {
  if (!commission::commissioning_required(config)) return;
  config.operator_ui.reduced_speed_at_start = true;
  const commission::RecordCheck check = commission::check_record(config, config_path);
  if (check.valid) return;
  config.operator_ui.full_speed_locked = true;
  std::fprintf(stderr, "aca run: %s: reduced speed only (aca commission --config %s)\n",
               check.reason.c_str(), config_path.c_str());
}

}  // namespace

const char* const kRunUsage = kUsage;

int cmd_run(int argc, char** argv) {
  Args args(argc, argv,
            {"config", "duration", "report", "telemetry", "telemetry-max-mb", "telemetry-keep",
             "canlog", "scenario"},
            {"dry-run", "no-rt"});
  if (!args.ok() || !args.has("config")) {
    std::fprintf(stderr, "aca run: %s\n%s",
                 args.ok() ? "--config is required" : args.error().c_str(), kUsage);
    return box::kExitBadInput;
  }
  config::LoadResult config = config::load_config(args.get("config"));
  if (!config.config) {
    std::fprintf(stderr, "%s\n", config.error.c_str());
    return box::kExitBadInput;
  }
  apply_commissioning(*config.config, args.get("config"));
  // Static: the paced cell keeps a pointer to it for the whole run.
  static sim::ScenarioLoad scenario;
  if (args.has("scenario")) {
    scenario = sim::load_scenario(args.get("scenario"));
    if (!scenario.ok) {
      std::fprintf(stderr, "%s\n", scenario.error.c_str());
      return box::kExitBadInput;
    }
  }
  box::BoxOptions options;
  options.dry_run = args.has("dry-run");
  options.use_rt = !args.has("no-rt");
  options.telemetry_csv = args.get("telemetry");
  options.canlog = args.get("canlog");
  std::uint64_t max_mb = kDefaultTelemetryMaxMb, keep = kDefaultTelemetryKeep;
  if ((args.has("telemetry-max-mb") && !args.get_u64("telemetry-max-mb", max_mb, 0, 1u << 20)) ||
      (args.has("telemetry-keep") && !args.get_u64("telemetry-keep", keep, 1, 1000))) {
    std::fprintf(stderr, "aca run: %s\n%s", args.error().c_str(), kUsage);
    return box::kExitBadInput;
  }
  options.telemetry_max_bytes = max_mb << 20;
  options.telemetry_keep = static_cast<int>(keep);
  options.cell =
      sim::paced_cell_for(*config.config, args.has("scenario") ? &scenario.scenario : nullptr);
  if (args.has("duration")) {
    const std::string text = args.get("duration");  // end points into it: it must outlive the check
    char* end = nullptr;
    options.duration_s = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(options.duration_s > 0)) {
      std::fprintf(stderr, "aca run: --duration: not a positive number of seconds\n");
      return box::kExitBadInput;
    }
  }
  const box::BoxRun run = box::run_realtime(*config.config, options);
  if (!run.rt.refused.empty()) std::fprintf(stderr, "aca run: %s", run.rt.refused.c_str());
  if (!run.ok) {
    std::fprintf(stderr, "aca run: %s\n", run.error.c_str());
    return box::kExitRunTimeError;
  }
  print_run(run);
  if (args.has("report"))
    write_report(args.get("report"), args, run, options.dry_run, config.config->operator_ui);
  const int status = box::exit_status(run.report, run.shutdown_complete);
  if (status != box::kExitClean) {
    std::fprintf(
        stderr, "aca run: ended in %s (%s): exit status %d\n", run.report.final_state.c_str(),
        run.report.stop_reason.empty() ? "no stop reason" : run.report.stop_reason.c_str(), status);
  }
  return status;
}

}  // namespace aca::app
