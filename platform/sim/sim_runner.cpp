#include "platform/sim/sim_runner.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/common/rt_state.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "platform/canlog/candump_writer.hpp"
#include "platform/canlog/logging_can_port.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/memory/painted_stack.hpp"
#include "platform/report/telemetry_csv.hpp"
#include "platform/sim/sim_world.hpp"
#include "platform/sim/virtual_clock.hpp"

namespace aca::sim {
namespace {

// The firmware's big state and the simulated cell: static, one per process, like on the box.
ACA_RT_STATE ControlStorage g_storage;
ACA_RT_STATE canlog::CanLogRing g_can_log;

struct SimContext {
  const Config* config = nullptr;
  const Scenario* scenario = nullptr;
  report::TelemetryCsvWriter* csv = nullptr;
  std::FILE* canlog = nullptr;
  VirtualClock clock;
  hal::MonotonicClock stopwatch;
  SimWorld world;
  ControlLoop loop;
  std::uint64_t hash = kHashSeed;
  // Ground truth of the cell, for the safety figures (never an input of the controller).
  double true_separation_m = -1.0;
  double true_min_separation_m = 1e9;
  TimeNs under_dmin_ns = 0;
  std::int64_t contacts = 0;
  std::int64_t robot_caused = 0;
  std::int64_t human_caused = 0;
  JointVector previous_q = JointVector::Zero();
  std::uint64_t allocations = 0;
  TimeNs wall_ns = 0;
};

void drain_telemetry(SimContext& c) {
  TelemetryRecord r;
  while (c.loop.telemetry().pop(r)) {
    r.true_separation_m = c.true_separation_m;
    c.hash = hash_decided(r, c.hash);
    if (c.csv != nullptr) c.csv->write(r);
  }
  if (c.canlog != nullptr) canlog::drain_candump(g_can_log, c.canlog, 0, "can0");
}

// The safety figures from the true cell after a cycle: how close the true arm is to the true
// people, and, when closer than D_HR_min, whether the arm's own motion closed the gap (measured
// against where the arm was a cycle before, the people where they are now).
void account_truth(SimContext& c) {
  const RobotModel& robot = c.loop.robot();
  const JointVector q = c.world.true_arm_q();
  const double sep = c.world.true_separation(robot, q);
  if (!std::isfinite(sep)) {
    c.true_separation_m = -1.0;
  } else {
    c.true_separation_m = sep;
    c.true_min_separation_m = std::min(c.true_min_separation_m, sep);
    if (sep <= 0.0) ++c.contacts;
    if (sep < c.config->safety.d_hr_min_m) {
      c.under_dmin_ns += c.config->loop.period_ns;
      const double before = c.world.true_separation(robot, c.previous_q);
      if (sep < before - 1e-4) {
        ++c.robot_caused;
      } else {
        ++c.human_caused;
      }
    }
  }
  c.previous_q = q;
}

// The control thread: boot, then one cycle per period of virtual time.
void control_thread(void* arg) {
  auto& c = *static_cast<SimContext*>(arg);
  c.world.boot(*c.config, *c.scenario, 0, ControlLoop::path_start(*c.config));
  ControlIo io;
  io.clock = &c.clock;
  io.stopwatch = &c.stopwatch;
  canlog::LoggingCanPort logged(c.world.can_port(), c.clock, g_can_log);
  io.can = c.canlog != nullptr ? static_cast<hal::CanPort*>(&logged) : &c.world.can_port();
  io.skeleton = &c.world.skeleton_sensor();
  c.loop.boot(*c.config, io, g_storage);
  c.loop.command(SupervisorEvent::kStart);
  c.previous_q = c.world.true_arm_q();

  const TimeNs period = c.config->loop.period_ns;
  const auto cycles = static_cast<std::uint64_t>(from_seconds(c.scenario->duration_s) / period);
  const std::uint64_t before = memory::counted_allocations();
  const TimeNs wall_start = c.stopwatch.ticks_ns();
  memory::arm_allocation_counter();
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const TimeNs intended = static_cast<TimeNs>(k) * period;
    c.clock.sleep_until(intended);
    c.world.step_to(intended);
    if (k + 1 == cycles) c.loop.command(SupervisorEvent::kStop);
    c.loop.run_cycle(intended);
    account_truth(c);
    drain_telemetry(c);
  }
  memory::disarm_allocation_counter();
  c.wall_ns = c.stopwatch.ticks_ns() - wall_start;
  c.allocations = memory::counted_allocations() - before;
}

}  // namespace

SimRun run_scenario(const Config& config, const Scenario& scenario, const SimOutputs& outputs) {
  SimRun run;
  report::TelemetryCsvWriter csv;
  if (!outputs.telemetry_csv.empty() && !csv.open(outputs.telemetry_csv)) {
    run.error = outputs.telemetry_csv + ": cannot write the telemetry file";
    return run;
  }
  static SimContext context;  // big (the cell); static like the rest of the real-time state
  // Only the per-run fields are reset; the loop and the world re-initialise themselves at boot.
  context.hash = kHashSeed;
  context.true_separation_m = -1.0;
  context.true_min_separation_m = 1e9;
  context.under_dmin_ns = 0;
  context.contacts = context.robot_caused = context.human_caused = 0;
  context.allocations = 0;
  context.wall_ns = 0;
  context.clock.reset();
  context.config = &config;
  context.scenario = &scenario;
  context.csv = csv.is_open() ? &csv : nullptr;
  context.canlog = nullptr;
  static char canlog_buffer[1 << 16];
  if (!outputs.canlog.empty()) {
    context.canlog = std::fopen(outputs.canlog.c_str(), "w");
    if (context.canlog == nullptr) {
      run.error = outputs.canlog + ": cannot write the CAN log";
      return run;
    }
    std::setvbuf(context.canlog, canlog_buffer, _IOFBF, sizeof canlog_buffer);
  }
  memory::PaintedStack stack(config.rt.stack_bytes);
  const bool ran = stack.run(control_thread, &context, run.error);
  if (context.canlog != nullptr) std::fclose(context.canlog);
  if (!ran) return run;

  run.report = report::collect_report(context.loop, config);
  run.report.heap_allocations_in_loop = context.allocations;
  const memory::StackReport s = stack.report();
  run.report.stack_size_bytes = s.size_bytes;
  run.report.stack_high_water_bytes = s.high_water_bytes;
  run.report.telemetry_hash = context.hash;
  run.report.true_min_separation_m =
      context.true_min_separation_m < 1e8 ? context.true_min_separation_m : -1.0;
  run.report.time_under_dmin_s = to_seconds(context.under_dmin_ns);
  run.report.contacts = context.contacts;
  run.report.robot_caused_violations = context.robot_caused;
  run.report.human_caused_violations = context.human_caused;
  run.report.sim_time_s =
      to_seconds(static_cast<TimeNs>(run.report.cycles) * config.loop.period_ns);
  run.report.wall_time_s = to_seconds(context.wall_ns);
  run.report.realtime_factor =
      context.wall_ns > 0 ? run.report.sim_time_s / run.report.wall_time_s : 0.0;
  run.ok = true;
  return run;
}

}  // namespace aca::sim
