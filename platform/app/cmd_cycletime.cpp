// aca cycletime: the control loop's cycle time in the manner of cyclictest. Runs the real loop
// in real time (simulated devices on a host, the configured ones on the box) and reports wake-up
// latency and compute time, whole cycle and per stage. With a depth camera it reports the
// perception task's time per frame apart: it runs on its own thread, not in the control cycle.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/app/tool_scripts.hpp"
#include "platform/box/box_runner.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/sim/paced_cell.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca cycletime [--cycles N] [--period-us P] [--rt] [--json FILE] [--plot FILE]\n"
    "                     [--config FILE] [--scenario FILE] [--camera skeleton|depth]\n";

// The Kinect's frame period: the perception task's time per frame is a share of it.
constexpr double kFramePeriodUs = 1e6 / 30.0;

void print_row(const char* name, const report::LatencySummary& s, double period_us) {
  std::printf("  %-14s %8.1f %8.1f %8.0f %8.0f %8.0f %8.1f %7.2f%%\n", name, s.min_us, s.mean_us,
              s.p50_us, s.p99_us, s.p999_us, s.max_us, 100.0 * s.p999_us / period_us);
}

void print_text(const box::BoxRun& run) {
  const report::RunReport& r = run.report;
  std::printf("aca cycletime: %llu cycles, period %.0f us, overruns %llu, missed wake-ups %llu\n",
              static_cast<unsigned long long>(r.cycles), r.period_us,
              static_cast<unsigned long long>(r.overruns),
              static_cast<unsigned long long>(run.missed_wakeups));
  std::printf("  measurements %llu; second track: frames superseded %llu, forced parts %llu\n",
              static_cast<unsigned long long>(r.measurements),
              static_cast<unsigned long long>(r.second_frames_superseded),
              static_cast<unsigned long long>(r.second_forced_parts));
  std::printf("  SCHED_FIFO %s, memory locked %s, CPU pinned %s\n",
              run.rt.fifo_scheduled ? "yes" : "no", run.rt.memory_locked ? "yes" : "no",
              run.rt.cpu_pinned ? "yes" : "no");
  std::printf("  %-14s %8s %8s %8s %8s %8s %8s %8s\n", "(us)", "min", "mean", "p50", "p99", "p99.9",
              "max", "p99.9/T");
  print_row("wake latency", r.wake_latency, r.period_us);
  print_row("compute", r.compute, r.period_us);
  for (int s = 0; s < kStageCount; ++s) {
    print_row(kStageName[static_cast<std::size_t>(s)], r.stages[static_cast<std::size_t>(s)],
              r.period_us);
  }
  if (run.perception != nullptr) {
    // Its last column is the share of the camera's frame period (30 Hz), the task's budget.
    std::printf(
        "  perception thread, per frame (%llu frames, not in the cycle's compute;"
        " last column: p99.9 / 33.3 ms frame period):\n",
        static_cast<unsigned long long>(run.perception->frames()));
    print_row("perception/fr", report::summarize(run.perception->frame_time()), kFramePeriodUs);
  }
  std::printf("  percentiles are 1 us bucket upper edges; min, mean and max are exact\n");
}

bool write_json(const std::string& path, const box::BoxRun& run) {
  const report::RunReport& r = run.report;
  report::JsonWriter json;
  json.begin_object()
      .integer("cycles", static_cast<std::int64_t>(r.cycles))
      .number("period_us", r.period_us)
      .integer("overruns", static_cast<std::int64_t>(r.overruns))
      .integer("missed_wakeups", static_cast<std::int64_t>(run.missed_wakeups))
      .boolean("sched_fifo", run.rt.fifo_scheduled)
      .boolean("memory_locked", run.rt.memory_locked)
      .boolean("cpu_pinned", run.rt.cpu_pinned)
      .number("compute_share_p999", r.compute.p999_us / r.period_us)
      .number("compute_share_mean", r.compute.mean_us / r.period_us)
      .integer("heap_allocations_in_loop", static_cast<std::int64_t>(r.heap_allocations_in_loop))
      .integer("measurements", static_cast<std::int64_t>(r.measurements))
      .integer("second_frames_superseded", static_cast<std::int64_t>(r.second_frames_superseded))
      .integer("second_forced_parts", static_cast<std::int64_t>(r.second_forced_parts));
  report::write_latency(json, "latency_us", r.wake_latency);
  report::write_latency(json, "compute_us", r.compute);
  json.begin_object("stages");
  for (int s = 0; s < kStageCount; ++s) {
    report::write_latency(json, kStageName[static_cast<std::size_t>(s)],
                          r.stages[static_cast<std::size_t>(s)]);
  }
  json.end_object();
  if (run.perception != nullptr) {
    json.integer("perception_frames", static_cast<std::int64_t>(run.perception->frames()));
    report::write_latency(json, "perception_frame_us",
                          report::summarize(run.perception->frame_time()));
  }
  json.begin_object("histograms");
  report::write_histogram(json, "latency", run.timing->wake_latency);
  report::write_histogram(json, "compute", run.timing->compute);
  if (run.perception != nullptr) {
    report::write_histogram(json, "perception_frame", run.perception->frame_time());
  }
  json.end_object();
  json.end_object();
  std::ofstream out(path);
  out << json.str() << "\n";
  return static_cast<bool>(out);
}

}  // namespace

const char* const kCycletimeUsage = kUsage;

int cmd_cycletime(int argc, char** argv) {
  Args args(argc, argv, {"cycles", "period-us", "json", "plot", "config", "scenario", "camera"},
            {"rt"});
  std::uint64_t cycles = 5000;
  std::uint64_t period_us = 0;
  if (args.has("cycles")) args.get_u64("cycles", cycles);
  if (args.has("period-us")) args.get_u64("period-us", period_us);
  if (!args.ok()) {
    std::fprintf(stderr, "aca cycletime: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  config::LoadResult config = config::load_config(args.get("config", "config/sim.toml"));
  if (!config.config) {
    std::fprintf(stderr, "%s\n", config.error.c_str());
    return 2;
  }
  if (period_us != 0) {
    if (period_us < 250 || period_us > 100000) {
      std::fprintf(stderr, "aca cycletime: --period-us must be within [250, 100000]\n");
      return 2;
    }
    config.config->loop.period_ns = static_cast<TimeNs>(period_us) * kNsPerUs;
  }
  config.config->loop.overrun_stop_cycles = 0;  // measure, never stop
  sim::ScenarioLoad scenario = sim::load_scenario(args.get("scenario", "scenarios/paper.toml"));
  if (!scenario.ok) {
    std::fprintf(stderr, "%s\n", scenario.error.c_str());
    return 2;
  }
  // --camera overrides the scenario's [sensor] camera, as in aca sim.
  if (args.has("camera")) {
    const std::string camera = args.get("camera");
    if (camera != "skeleton" && camera != "depth") {
      std::fprintf(stderr, "aca cycletime: --camera must be skeleton or depth\n%s", kUsage);
      return 2;
    }
    scenario.scenario.sensor.camera =
        camera == "depth" ? sim::SimCamera::kDepth : sim::SimCamera::kSkeleton;
  }
  box::BoxOptions options;
  options.max_cycles = cycles;
  options.use_rt = args.has("rt");
  config.config->rt.enabled = options.use_rt;
  options.cell = sim::paced_cell_for(*config.config, &scenario.scenario);
  const box::BoxRun run = box::run_realtime(*config.config, options);
  if (options.use_rt && !run.rt.refused.empty()) {
    std::fprintf(stderr, "aca cycletime: --rt: %s", run.rt.refused.c_str());
  }
  if (!run.ok) {
    std::fprintf(stderr, "aca cycletime: %s\n", run.error.c_str());
    return 1;
  }
  print_text(run);
  const std::string json_path =
      args.get("json", args.has("plot") ? args.get("plot") + ".json" : "");
  if (!json_path.empty() && !write_json(json_path, run)) {
    std::fprintf(stderr, "aca cycletime: %s: cannot write\n", json_path.c_str());
    return 1;
  }
  if (args.has("plot")) {
    if (!run_tool_script("cycletime", "plot_cycletime.py", json_path + " " + args.get("plot")))
      return 1;
  }
  return 0;
}

}  // namespace aca::app
