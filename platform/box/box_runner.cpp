#include "platform/box/box_runner.hpp"

#include <atomic>
#include <csignal>
#include <thread>

#include "hal/posix/monotonic_clock.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/memory/painted_stack.hpp"
#include "platform/report/telemetry_csv.hpp"
#include "platform/sim/sim_world.hpp"
#include "platform/storage/control_storage.hpp"

namespace aca::box {
namespace {

std::atomic<bool> g_stop_requested{false};

void on_signal(int) {
  g_stop_requested.store(true);
}

struct BoxContext {
  const Config* config = nullptr;
  const BoxOptions* options = nullptr;
  BoxRun* run = nullptr;
  hal::MonotonicClock clock;
  hal::SocketCanPort socketcan{clock};
  // Simulated devices for the backends the config sets to sim (a dry run on a host, or a
  // commissioning run with real Kinect and simulated drives).
  sim::Scenario no_scenario;
  sim::SimWorld world;
  ControlLoop loop;
  std::atomic<bool> loop_done{false};
  std::uint64_t allocations = 0;
  TimeNs started = 0;
  TimeNs finished = 0;
};

bool wired(BoxContext& c, ControlIo& io, std::string& error) {
  io.clock = &c.clock;
  io.stopwatch = &c.clock;
  c.world.boot(*c.config, c.options->scenario != nullptr ? *c.options->scenario : c.no_scenario,
               c.clock.now(), ControlLoop::path_start(*c.config));
  if (c.config->drives.bus.backend == CanBackend::kSocketCan) {
    char reason[160] = {};
    if (!c.socketcan.open(c.config->drives.bus.interface.data(), c.config->drives.bus.node_ids,
                          reason, sizeof reason)) {
      error = std::string("CAN interface ") + c.config->drives.bus.interface.data() + ": " + reason;
      return false;
    }
    io.can = &c.socketcan;
  } else {
    io.can = &c.world.can_port();
  }
  if (c.config->camera.backend != CameraBackend::kSimSkeleton) {
    error = "only camera.backend = \"sim_skeleton\" is available in this binary yet";
    return false;
  }
  io.skeleton = &c.world.skeleton_sensor();
  return true;
}

void control_thread(void* arg) {
  auto& c = *static_cast<BoxContext*>(arg);
  if (c.options->use_rt && c.config->rt.enabled) apply_thread_settings(c.config->rt, c.run->rt);
  ControlIo io;
  if (!wired(c, io, c.run->error)) {
    c.loop_done = true;
    return;
  }
  c.loop.boot(*c.config, io, platform::control_storage());
  if (!c.options->dry_run) c.loop.command(SupervisorEvent::kStart);

  const TimeNs period = c.config->loop.period_ns;
  const TimeNs end = c.options->duration_s > 0 ? from_seconds(c.options->duration_s) : 0;
  c.started = c.clock.now();
  TimeNs next = c.started;
  const std::uint64_t before = memory::counted_allocations();
  memory::arm_allocation_counter();
  // The stop is commanded kStopCycles before the end, so the drives see it and the run has
  // exactly max_cycles cycles.
  constexpr std::uint64_t kStopCycles = 3;
  bool stopping = false;
  std::uint64_t cycles_after_stop = 0;
  while (cycles_after_stop < kStopCycles) {
    c.clock.sleep_until(next);
    c.world.step_to(c.clock.now());
    const bool limit =
        (end > 0 && next - c.started >= end) ||
        (c.options->max_cycles > 0 && c.loop.cycles() + kStopCycles >= c.options->max_cycles);
    if (!stopping && (limit || g_stop_requested.load())) {
      c.loop.command(SupervisorEvent::kStop);
      stopping = true;
    }
    c.loop.run_cycle(next);
    if (stopping) ++cycles_after_stop;
    next += period;
    // A cycle that ran past the next boundary: skip the boundaries already gone, count them.
    const TimeNs now = c.clock.now();
    while (next < now) {
      next += period;
      ++c.run->missed_wakeups;
    }
  }
  memory::disarm_allocation_counter();
  c.allocations = memory::counted_allocations() - before;
  c.finished = c.clock.now();
  c.loop_done = true;
}

// Drains the telemetry ring while the loop runs, so a long run never fills it.
void logger_thread(BoxContext& c, report::TelemetryCsvWriter& csv) {
  TelemetryRecord r;
  while (true) {
    const bool done = c.loop_done.load();
    while (c.loop.telemetry().pop(r)) csv.write(r);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

BoxRun run_realtime(const Config& config, const BoxOptions& options) {
  BoxRun run;
  static BoxContext context;
  context.config = &config;
  context.options = &options;
  context.run = &run;
  context.loop_done = false;
  g_stop_requested = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (options.use_rt && config.rt.enabled) lock_memory(run.rt);

  report::TelemetryCsvWriter csv;
  if (!options.telemetry_csv.empty() && !csv.open(options.telemetry_csv)) {
    run.error = options.telemetry_csv + ": cannot write the telemetry file";
    return run;
  }
  memory::PaintedStack stack(config.rt.stack_bytes);
  std::thread logger;
  if (csv.is_open()) logger = std::thread([&] { logger_thread(context, csv); });
  const bool started = stack.run(control_thread, &context, run.error);
  context.loop_done = true;
  if (logger.joinable()) logger.join();
  if (!started || !run.error.empty()) return run;

  run.report = report::collect_report(context.loop, config);
  run.timing = &context.loop.timing();
  run.report.heap_allocations_in_loop = context.allocations;
  const memory::StackReport s = stack.report();
  run.report.stack_size_bytes = s.size_bytes;
  run.report.stack_high_water_bytes = s.high_water_bytes;
  run.report.wall_time_s = to_seconds(context.finished - context.started);
  run.report.sim_time_s = run.report.wall_time_s;
  run.report.realtime_factor = 1.0;
  run.ok = true;
  return run;
}

}  // namespace aca::box
