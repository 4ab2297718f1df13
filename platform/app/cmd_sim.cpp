// aca sim: run a scenario in the simulated cell and report.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/app/tool_scripts.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "platform/sim/sim_runner.hpp"
#include "platform/suite/worker_pool.hpp"

namespace aca::app {
namespace {

constexpr unsigned kMaxJobs = 256;  // worker processes: far more than any machine's cores
constexpr std::uint64_t kMaxSuiteRuns = 1000000;  // a million 20 s runs: weeks of cell time

constexpr const char* kUsage =
    "usage: aca sim --scenario FILE [--config FILE] [--seed N] [--report FILE.json]\n"
    "               [--telemetry FILE.csv] [--plots DIR] [--canlog FILE.log]\n"
    "               [--strategy expert|flacco] [--camera skeleton|depth] [--compare]\n"
    "               [--record DIR] [--no-empty-cell] [--cycles N]\n"
    "       aca sim --suite N [--seed S] [--config FILE] [--report FILE.json]\n"
    "               [--strategy expert|flacco] [--camera skeleton|depth]\n"
    "               [--jobs J] [--shard I/M] [--only K [--telemetry FILE.csv]]\n"
    "       aca sim --suite N [--seed S] [--config FILE] [--camera skeleton|depth]\n"
    "               --only K --write-scenario FILE.toml\n";

bool write_report(const std::string& path, const sim::Scenario& scenario,
                  const report::RunReport& r) {
  report::JsonWriter json;
  json.begin_object();
  json.text("scenario", scenario.file).integer("seed", static_cast<std::int64_t>(scenario.seed));
  report::write_fields(json, r);
  json.end_object();
  std::ofstream out(path);
  out << json.str() << "\n";
  return static_cast<bool>(out);
}

// --strategy overrides the config's [planning] strategy; false (and a message) on a bad name.
bool apply_strategy(const Args& args, Config& config) {
  if (!args.has("strategy")) return true;
  const std::string name = args.get("strategy");
  if (name != "expert" && name != "flacco") {
    std::fprintf(stderr, "aca sim: --strategy must be expert or flacco\n%s", kUsage);
    return false;
  }
  config.strategy = name == "flacco" ? Strategy::kFlacco : Strategy::kExpert;
  return true;
}

// --camera overrides the scenario's [sensor] camera (left alone when not given); false (and a
// message) on a bad name.
bool parse_camera(const Args& args, sim::SimCamera* camera) {
  if (!args.has("camera")) return true;
  const std::string name = args.get("camera");
  if (name != "skeleton" && name != "depth") {
    std::fprintf(stderr, "aca sim: --camera must be skeleton or depth\n%s", kUsage);
    return false;
  }
  *camera = name == "depth" ? sim::SimCamera::kDepth : sim::SimCamera::kSkeleton;
  return true;
}

// --suite's own options: --only, --shard, --jobs (default: every processor this process may
// use); false (and a message) when malformed.
bool parse_suite_options(Args& args, SuiteRequest* request) {
  std::uint64_t value = 0;
  if (args.has("only") && args.get_u64("only", value))
    request->only = static_cast<std::int64_t>(value);
  request->jobs = suite::available_cpus();
  request->camera = sim::SimCamera::kDepth;  // the box's real input, unless --camera says
                                             // otherwise
  if (args.has("jobs") && args.get_u64("jobs", value)) {
    if (value < 1 || value > kMaxJobs) {
      std::fprintf(stderr, "aca sim: --jobs must be 1..%u\n", kMaxJobs);
      return false;
    }
    request->jobs = static_cast<unsigned>(value);
  }
  std::string error;
  if (args.has("shard") && !suite::parse_shard(args.get("shard"), &request->shard, &error)) {
    std::fprintf(stderr, "aca sim: --shard: %s\n", error.c_str());
    return false;
  }
  if (args.has("shard") && args.has("only")) {
    std::fprintf(stderr, "aca sim: --only and --shard: give one of them\n");
    return false;
  }
  return parse_camera(args, &request->camera);
}

// The plots are matplotlib's (tools/plot_run.py): Debian's python3-matplotlib.
bool draw_plots(const std::string& telemetry, const std::string& dir, const Config& config) {
  std::filesystem::create_directories(dir);
  if (!run_tool_script("sim", "plot_run.py",
                       telemetry + " " + dir + " " + std::to_string(config.safety.d_hr_min_m))) {
    return false;
  }
  std::printf("plots: %s\n", dir.c_str());
  return true;
}

// Table 2 of the paper, side by side with both strategies run here on the same scenario.
int compare_strategies(const Config& base, const sim::Scenario& scenario) {
  std::printf("Table 2 on %s (seed %llu)\n", scenario.file.c_str(),
              static_cast<unsigned long long>(scenario.seed));
  std::printf("  %-34s %10s %10s %12s %10s %10s %10s %10s %10s\n", "", "avoid. s", "avoid. n",
              "route +mm", "min sep m", "<Dmin s", "robot-viol", "throughput", "changes/min");
  for (const Strategy strategy : {Strategy::kExpert, Strategy::kFlacco}) {
    Config config = base;
    config.strategy = strategy;
    const sim::SimRun run = sim::run_scenario(config, scenario, {});
    if (!run.ok) {
      std::fprintf(stderr, "aca sim: %s\n", run.error.c_str());
      return 1;
    }
    const report::RunReport& r = run.report;
    std::printf("  %-34s %10.1f %10lld %12.0f %10.3f %10.2f %10lld %10.3f %10.1f\n",
                strategy == Strategy::kExpert ? "ours (expert system + APF)"
                                              : "Flacco 2012 baseline (ours)",
                r.avoidance_time_s, static_cast<long long>(r.avoidance_number),
                r.increased_route_mm, r.true_min_separation_m, r.time_under_dmin_s,
                static_cast<long long>(r.robot_caused_violations), r.throughput_ratio,
                r.mode_changes_per_min);
  }
  std::printf("  %-34s %10.1f %10d %12d\n", "paper: Du et al. 2018", 5.1, 3, 976);
  std::printf("  %-34s %10.1f %10d %12d\n", "paper: Flacco et al. 2012", 12.7, 5, 963);
  return 0;
}

// --write-scenario: run K of the suite as a scenario file (its config named relative to the
// file's folder; the camera left to the config or to --camera when it is run), not run.
int write_suite_scenario(const Config& config, const SuiteRequest& request,
                         const std::string& path) {
  if (request.only < 0) {
    std::fprintf(stderr, "aca sim: --write-scenario needs --only K\n");
    return 2;
  }
  sim::Scenario s = sim::random_scenario(config, request.seed, static_cast<int>(request.only));
  namespace fs = std::filesystem;
  const fs::path folder = fs::absolute(path).parent_path();
  const std::string config_path =
      fs::relative(fs::absolute(request.config_path), folder).generic_string();
  std::ofstream out(path);
  out << "# aca sim --suite " << request.count << " --seed " << request.seed << " --only "
      << request.only << " (docs/suites.md, situations)\n"
      << sim::scenario_toml(s, config_path);
  if (!out) {
    std::fprintf(stderr, "aca sim: %s: cannot write\n", path.c_str());
    return 1;
  }
  return 0;
}

// aca sim --suite N ...: the options, the config, then the suite (cmd_sim_suite.cpp).
int suite_command(Args& args) {
  SuiteRequest request;
  args.get_u64("suite", request.count);
  if (args.has("seed")) args.get_u64("seed", request.seed);
  if (!parse_suite_options(args, &request)) return 2;
  request.report_path = args.get("report");
  request.telemetry_csv = args.get("telemetry");
  request.config_path = args.get("config", "config/sim.toml");
  const config::LoadResult config = config::load_config(request.config_path);
  if (!args.ok() || !config.config) {
    std::fprintf(stderr, "%s\n", args.ok() ? config.error.c_str() : args.error().c_str());
    return 2;
  }
  if (request.count < 1 || request.count > kMaxSuiteRuns) {
    std::fprintf(stderr, "aca sim: --suite must be 1..%llu runs\n",
                 static_cast<unsigned long long>(kMaxSuiteRuns));
    return 2;
  }
  if (request.only >= static_cast<std::int64_t>(request.count)) {
    std::fprintf(stderr, "aca sim: --only %lld is not a run of --suite %llu (0..N-1)\n",
                 static_cast<long long>(request.only),
                 static_cast<unsigned long long>(request.count));
    return 2;
  }
  Config suite_config = *config.config;
  if (!apply_strategy(args, suite_config)) return 2;
  if (args.has("write-scenario"))
    return write_suite_scenario(suite_config, request, args.get("write-scenario"));
  return run_suite(suite_config, request);
}

}  // namespace

const char* const kSimUsage = kUsage;

int cmd_sim(int argc, char** argv) {
  Args args(argc, argv,
            {"scenario", "config", "seed", "report", "telemetry", "plots", "canlog", "suite",
             "strategy", "record", "camera", "only", "jobs", "shard", "cycles", "write-scenario"},
            {"compare", "no-empty-cell"});
  if (args.ok() && args.has("suite")) return suite_command(args);
  if (args.ok() && !args.has("scenario")) {
    std::fprintf(stderr, "aca sim: --scenario or --suite is required\n%s", kUsage);
    return 2;
  }
  if (!args.ok()) {
    std::fprintf(stderr, "aca sim: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  sim::ScenarioLoad scenario = sim::load_scenario(args.get("scenario"));
  if (!scenario.ok) {
    std::fprintf(stderr, "%s\n", scenario.error.c_str());
    return 2;
  }
  if (!parse_camera(args, &scenario.scenario.sensor.camera)) return 2;
  if (args.has("seed") && !args.get_u64("seed", scenario.scenario.seed)) {
    std::fprintf(stderr, "aca sim: %s\n", args.error().c_str());
    return 2;
  }
  const config::LoadResult config =
      config::load_config(args.get("config", scenario.scenario.config_path));
  if (!config.config) {
    std::fprintf(stderr, "%s\n", config.error.c_str());
    return 2;
  }
  // --cycles: the scenario's first N cycles only (a soak's shorter measurement).
  std::uint64_t cycles = 0;
  const auto max_cycles =
      static_cast<std::uint64_t>(from_seconds(sim::kMaxDurationS) / config.config->loop.period_ns);
  if (args.has("cycles") && !args.get_u64("cycles", cycles, 1, max_cycles)) {
    std::fprintf(stderr, "aca sim: %s\n", args.error().c_str());
    return 2;
  }
  if (cycles > 0) {
    scenario.scenario.duration_s =
        to_seconds(static_cast<TimeNs>(cycles) * config.config->loop.period_ns);
  }
  Config run_config = *config.config;
  if (!apply_strategy(args, run_config)) return 2;
  if (args.has("compare")) return compare_strategies(run_config, scenario.scenario);
  sim::SimOutputs outputs;
  outputs.telemetry_csv = args.get("telemetry");
  outputs.canlog = args.get("canlog");
  outputs.record_dir = args.get("record");  // depth camera runs: a fakenect recording
  // The empty-cell reference doubles a run; instruction counts want the run alone.
  outputs.empty_cell_reference = !args.has("no-empty-cell");
  // The plots are drawn from the telemetry: write it into the plot folder when not asked for.
  if (args.has("plots") && outputs.telemetry_csv.empty()) {
    std::filesystem::create_directories(args.get("plots"));
    outputs.telemetry_csv = args.get("plots") + "/telemetry.csv";
  }
  const sim::SimRun run = sim::run_scenario(run_config, scenario.scenario, outputs);
  if (!run.ok) {
    std::fprintf(stderr, "aca sim: %s\n", run.error.c_str());
    return 1;
  }
  std::printf("scenario %s (seed %llu)\n", scenario.scenario.file.c_str(),
              static_cast<unsigned long long>(scenario.scenario.seed));
  report::print_summary(stdout, run.report);
  if (args.has("report") && !write_report(args.get("report"), scenario.scenario, run.report)) {
    std::fprintf(stderr, "aca sim: %s: cannot write the report\n", args.get("report").c_str());
    return 1;
  }
  if (args.has("plots") && !draw_plots(outputs.telemetry_csv, args.get("plots"), run_config)) {
    return 1;
  }
  return 0;
}

}  // namespace aca::app
