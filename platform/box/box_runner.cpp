#include "platform/box/box_runner.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <thread>

#include "hal/posix/monotonic_clock.hpp"
#include "platform/box/depth_relay.hpp"
#include "platform/box/service_notify.hpp"
#include "platform/canlog/candump_writer.hpp"
#include "platform/canlog/logging_can_port.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/memory/painted_stack.hpp"
#include "platform/operator/operator_service.hpp"
#include "platform/report/telemetry_csv.hpp"
#include "platform/storage/control_storage.hpp"

namespace aca::box {
namespace {

std::atomic<bool> g_stop_requested{false};

// The process's start on the loop's clock: the report's times count from it (a static
// initialised before main, so close enough to the exec for a figure in seconds).
const TimeNs g_process_start = hal::MonotonicClock{}.now();

// The orderly shutdown (ramp, hold, disable, NMT pre-operational) takes well under a second; a
// drive that never answers must not keep the process alive past this.
constexpr TimeNs kShutdownBudgetNs = 3000 * kNsPerMs;

canlog::CanLogRing g_can_log;  // --canlog: every frame, drained by the logger thread

void on_signal(int) {
  g_stop_requested.store(true);
}

struct BoxContext {
  const Config* config = nullptr;
  const BoxOptions* options = nullptr;
  BoxRun* run = nullptr;
  hal::MonotonicClock clock;
  DepthRelay relay;  // the cell's simulated Kinect, handed to the perception thread
  hal::DepthCamera* cell_depth = nullptr;  // the cell's simulated Kinect, relayed
  hal::DepthCamera* camera = nullptr;      // what the perception thread polls (depth cameras)
  ControlLoop loop;
  OperatorChannel operator_channel;  // the loop's status snapshot and command mailbox
  std::atomic<bool> loop_done{false};
  std::atomic<bool> loop_booted{false};       // the loop's storage (its telemetry ring) is set up
  std::atomic<bool> perception_ready{false};  // the loop booted: the task is configured
  std::atomic<bool> perception_stop{false};
  std::atomic<std::uint64_t> cycles_run{0};  // the loop's health, as the service thread sees it
  TimeNs started = 0;
  TimeNs finished = 0;
  std::optional<canlog::LoggingCanPort> logged_can;
  std::FILE* canlog = nullptr;
};

// The devices: the config's real backends, the simulated cell's for the rest. The cell's depth
// camera renders on this thread, in the cell's step; the relay hands its frames to the perception
// thread.
bool wired(BoxContext& c, ControlIo& io, std::string& error) {
  io.clock = &c.clock;
  io.stopwatch = &c.clock;
  wiring::PacedCell* cell = c.options->cell;
  wiring::CellDevices devices;
  if (cell != nullptr) {
    cell->boot(c.clock);
    devices = cell->devices();
  }
  c.cell_depth = devices.depth;
  if (c.cell_depth != nullptr) {
    c.relay.reset();
    devices.depth = &c.relay;
  }
  if (!wiring::wire_devices(*c.config, cell != nullptr ? &devices : nullptr,
                            wiring::Backends::kFromConfig, c.clock, io, error)) {
    return false;
  }
  c.camera = io.camera;
  if (c.canlog != nullptr) {
    c.logged_can.emplace(*io.can, c.clock, g_can_log);
    io.can = &*c.logged_can;
  }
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
  c.loop.attach_operator(&c.operator_channel);
  c.loop.boot(*c.config, io, platform::control_storage());
  c.loop_booted.store(true, std::memory_order_release);
  if (!c.options->dry_run && c.config->operator_ui.start_at_boot) {
    c.loop.command(SupervisorEvent::kStart);
  }
  if (c.camera != nullptr) c.perception_ready.store(true, std::memory_order_release);

  const TimeNs period = c.config->loop.period_ns;
  const TimeNs end = c.options->duration_s > 0 ? from_seconds(c.options->duration_s) : 0;
  c.started = c.clock.now();
  TimeNs next = c.started;
  memory::arm_allocation_counter();
  // At the end (duration, max_cycles, SIGINT or SIGTERM) the loop shuts down in order: the
  // cycles run on until the drives are disabled and pre-operational (bounded).
  TimeNs stop_deadline = -1;
  while (stop_deadline < 0 || (!c.loop.shutdown_complete() && next < stop_deadline)) {
    c.clock.sleep_until(next);
    if (c.options->cell != nullptr) {
      c.options->cell->step_to(c.clock.now());
      if (c.cell_depth != nullptr) c.relay.forward(*c.cell_depth);
    }
    const bool limit = (end > 0 && next - c.started >= end) ||
                       (c.options->max_cycles > 0 && c.loop.cycles() >= c.options->max_cycles);
    if (stop_deadline < 0 && (limit || g_stop_requested.load())) {
      c.loop.request_shutdown();
      stop_deadline = next + kShutdownBudgetNs;
    }
    c.loop.run_cycle(next);
    c.cycles_run.fetch_add(1, std::memory_order_relaxed);
    next += period;
    // A cycle that ran past the next boundary: skip the boundaries already gone, count them.
    const TimeNs now = c.clock.now();
    while (next < now) {
      next += period;
      ++c.run->missed_wakeups;
    }
  }
  memory::disarm_allocation_counter();
  c.finished = c.clock.now();
  c.loop_done = true;
}

// The perception task on its own thread at normal priority (started from the main thread, so it
// inherits neither the control thread's SCHED_FIFO nor its CPU): each new frame as it arrives,
// else a 1 ms nap. Counted by the allocation counter like the control thread.
void perception_thread(BoxContext& c) {
  while (!c.perception_ready.load(std::memory_order_acquire)) {
    if (c.loop_done.load()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  PerceptionTask& task = c.loop.perception_task();
  memory::arm_allocation_counter();
  while (!c.perception_stop.load(std::memory_order_relaxed)) {
    if (!task.poll(*c.camera)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  memory::disarm_allocation_counter();
}

// Tells systemd (Type=notify) that the loop runs and, every half watchdog period, that it still
// cycles: a control thread that hangs or dies stops the pings, and systemd kills the service.
void service_thread(BoxContext& c, ServiceNotifier& notifier) {
  const TimeNs period = notifier.watchdog_period();
  const TimeNs nap = period > 0 ? period / 2 : 50 * kNsPerMs;
  std::uint64_t seen = 0;
  bool ready = false;
  while (!c.loop_done.load()) {
    const std::uint64_t cycles = c.cycles_run.load(std::memory_order_relaxed);
    if (cycles > seen) {
      if (!ready) notifier.ready();
      ready = true;
      if (period > 0) notifier.watchdog();
      seen = cycles;
    }
    std::this_thread::sleep_for(std::chrono::nanoseconds(nap));
  }
  notifier.stopping();
}

// The operator interface (aca ctl, the status page, the terminal line) at normal priority,
// until the loop is done; it touches only the loop's operator channel.
void operator_thread(BoxContext& c, op::OperatorService& service) {
  while (!c.loop_done.load()) {
    service.service();
    std::this_thread::sleep_for(op::OperatorService::kPeriod);
  }
  service.service();  // the final state, for a last look
  service.close();
}

// Drains the telemetry and CAN log rings while the loop runs, so a long run never fills them.
void logger_thread(BoxContext& c, report::TelemetryCsvWriter& csv) {
  TelemetryRecord r;
  while (true) {
    const bool done = c.loop_done.load();
    // The ring exists once the loop booted (a failed boot has no records to drain).
    if (!c.loop_booted.load(std::memory_order_acquire)) {
      if (done) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    while (csv.is_open() && c.loop.telemetry().pop(r)) csv.write(r);
    if (c.canlog != nullptr) canlog::drain_candump(g_can_log, c.canlog, 0, "can0");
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
  context.loop_booted = false;
  context.perception_ready = false;
  context.perception_stop = false;
  context.camera = nullptr;
  context.cell_depth = nullptr;
  g_stop_requested = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (options.use_rt && config.rt.enabled) lock_memory(run.rt);

  report::TelemetryCsvWriter csv;
  if (!options.telemetry_csv.empty() &&
      !csv.open(options.telemetry_csv, options.telemetry_max_bytes, options.telemetry_keep)) {
    run.error = options.telemetry_csv + ": cannot write the telemetry file";
    return run;
  }
  context.canlog = nullptr;
  context.logged_can.reset();
  if (!options.canlog.empty()) {
    context.canlog = std::fopen(options.canlog.c_str(), "w");
    if (context.canlog == nullptr) {
      run.error = options.canlog + ": cannot write the CAN log";
      return run;
    }
  }
  context.operator_channel.reset();
  static op::OperatorService operator_service(context.operator_channel);
  if (!operator_service.open(config.operator_ui, run.error)) return run;
  memory::PaintedStack stack(config.rt.stack_bytes);
  std::thread logger;
  if (csv.is_open() || context.canlog != nullptr) {
    logger = std::thread([&] { logger_thread(context, csv); });
  }
  // Everything the armed threads (control, perception) allocate from here to the end.
  const std::uint64_t before = memory::counted_allocations();
  std::thread perception([&] { perception_thread(context); });
  context.cycles_run = 0;
  ServiceNotifier notifier;
  std::thread service;
  if (notifier.under_service_manager())
    service = std::thread([&] { service_thread(context, notifier); });
  std::thread operator_ui([&] { operator_thread(context, operator_service); });
  const bool started = stack.run(control_thread, &context, run.error);
  context.loop_done = true;
  context.perception_stop = true;
  perception.join();
  if (service.joinable()) service.join();
  operator_ui.join();
  wiring::release_devices();
  if (logger.joinable()) logger.join();
  if (context.canlog != nullptr) std::fclose(context.canlog);
  const std::uint64_t allocations = memory::counted_allocations() - before;
  if (!started || !run.error.empty()) return run;

  run.report = report::collect_report(context.loop, config, g_process_start);
  run.shutdown_complete = context.loop.shutdown_complete();
  run.timing = &context.loop.timing();
  if (context.camera != nullptr) run.perception = &context.loop.perception_task();
  run.report.heap_allocations_in_loop = allocations;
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
