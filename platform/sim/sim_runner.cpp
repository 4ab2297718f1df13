#include "platform/sim/sim_runner.hpp"

#include <algorithm>
#include <cmath>

#include "core/rt_state.hpp"
#include "firmware/safety/separation_guard.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "platform/canlog/candump_writer.hpp"
#include "platform/canlog/logging_can_port.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/memory/painted_stack.hpp"
#include "platform/report/telemetry_csv.hpp"
#include "platform/sim/kinect/fakenect_writer.hpp"
#include "platform/sim/sim_world.hpp"
#include "platform/sim/virtual_clock.hpp"
#include "platform/storage/control_storage.hpp"
#include "platform/wiring/device_wiring.hpp"

namespace aca::sim {
namespace {

// The firmware's big state and the simulated cell: static, one per process, like on the box.
ACA_RT_STATE canlog::CanLogRing g_can_log;

// The loop's stopwatch in the lockstep sim: real time, plus the stalls an overrun_burst fault
// puts into a cycle (the second reading of a cycle, after CAN decode, comes late by the stall),
// so a burst shows in the cycle's measured compute exactly as a host stall would, and nothing
// else of the run changes.
class StallingStopwatch final : public hal::StopwatchSource {
 public:
  explicit StallingStopwatch(const hal::StopwatchSource& real) : real_(real) {}
  TimeNs ticks_ns() const override {
    if (readings_until_stall_ > 0 && --readings_until_stall_ == 0) offset_ns_ += stall_ns_;
    return real_.ticks_ns() + offset_ns_;
  }
  void stall_next_cycle(TimeNs ns) {
    stall_ns_ = ns;
    readings_until_stall_ = 2;
  }

 private:
  const hal::StopwatchSource& real_;
  mutable TimeNs offset_ns_ = 0;
  mutable int readings_until_stall_ = 0;
  TimeNs stall_ns_ = 0;
};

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
  std::int64_t braking = 0;
  JointVector previous_q = JointVector::Zero();
  JointVector previous_qd_cmd = JointVector::Zero();  // the controller's last commanded velocity
  FakenectWriter* recorder = nullptr;
  CycleObserver* observer = nullptr;
  std::uint64_t non_finite_records = 0;
  TimeNs perception_visible_at = 0;  // the staged perception result reaches the loop then
  // Depth runs: the fused skeletons against the true joints at their capture time.
  std::array<report::ErrorHistogram, kJointCount> joint_error{};
  std::array<report::ErrorHistogram, report::kJointGroupCount> group_error{};
  std::array<std::int64_t, kJointCount> joint_visible{};  // detected frames it was visible in
  std::int64_t frames_with_person = 0;  // processed frames with a person in the cell
  std::int64_t frames_detected = 0;     // ... in which perception found one
  std::uint64_t allocations = 0;
  TimeNs wall_ns = 0;
};

void drain_telemetry(SimContext& c) {
  TelemetryRecord r;
  while (c.loop.telemetry().pop(r)) {
    r.true_separation_m = c.true_separation_m;
    if (!telemetry_finite(r)) ++c.non_finite_records;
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
  const double sep = c.world.true_separation(q);
  if (!std::isfinite(sep)) {
    c.true_separation_m = -1.0;
  } else {
    c.true_separation_m = sep;
    c.true_min_separation_m = std::min(c.true_min_separation_m, sep);
    if (sep <= 0.0) ++c.contacts;
    if (sep < c.config->safety.d_hr_min_m) {
      c.under_dmin_ns += c.config->loop.period_ns;
      const double before = c.world.true_separation(c.previous_q);
      // The arm closed in: its own doing, unless the controller was braking as hard as the
      // drives can (a stop already under way when the person came within D_HR_min).
      const PlanStep& step = platform::control_storage().avoidance.last().step;
      const bool braking = braking_at_limits(robot.limits(), c.previous_qd_cmd, step.qd_radps,
                                             to_seconds(c.config->loop.period_ns));
      if (sep < before - 1e-4) {
        ++(braking ? c.braking : c.robot_caused);
      } else {
        ++c.human_caused;
      }
    }
  }
  c.previous_q = q;
  c.previous_qd_cmd = platform::control_storage().avoidance.last().step.qd_radps;
}

// Depth runs: each processed frame's skeleton against the truth of the human the sensor would
// track, as he was when the frame was captured (it arrives a latency later).
void account_skeleton(SimContext& c, const perception::PerceptionResult& r,
                      const Eigen::Isometry3d& base_from_kinect) {
  if (r.verdict != perception::FrameVerdict::kProcessed) return;
  const HumanTruth* at_capture = c.world.observed_at_capture(r.skeleton.time_ns);
  if (at_capture == nullptr) return;
  ++c.frames_with_person;
  const SkeletonMeasurement& m = r.skeleton;
  if (!m.person_detected) return;
  ++c.frames_detected;
  const HumanTruth& truth = *at_capture;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!m.visible[j]) continue;
    const Eigen::Vector3d p_base_m = base_from_kinect * m.joint_kinect_m[j];
    const double error_m = (p_base_m - truth.joint_base_m[j]).norm();
    c.joint_error[j].add(error_m);
    c.group_error[static_cast<std::size_t>(report::joint_group(static_cast<int>(j)))].add(error_m);
    ++c.joint_visible[j];
  }
}

// The perception task between cycles, on virtual time like the rest of the cell: a new frame is
// processed after the cycle whose step delivered it (the joint history holds the arm's pose at
// its capture), and its result is staged until camera.perception_latency_ms has passed since
// then.
void perceive(SimContext& c, SimDepthCamera& camera, const Eigen::Isometry3d& base_from_kinect,
              TimeNs now) {
  // A hung task takes no frame: its last result stays the newest the loop ever gets.
  if (fault_active(*c.scenario, FaultKind::kPerceptionHang, now)) return;
  PerceptionTask& task = c.loop.perception_task();
  if (!task.poll(camera, Publish::kStage)) return;
  const perception::PerceptionResult& r = task.staged_message().result;
  account_skeleton(c, r, base_from_kinect);
  c.perception_visible_at = now + from_seconds(c.config->camera.perception_latency_s);
}

// The staged result becomes visible to the first cycle at or after its time.
void release_perception(SimContext& c, TimeNs t) {
  PerceptionTask& task = c.loop.perception_task();
  if (task.staged() && t >= c.perception_visible_at) task.publish();
}

// The world's step outside the allocation count while recording: the recording is the test
// bench's file output, not the controller's.
void step_world(SimContext& c, TimeNs t) {
  if (c.recorder != nullptr) memory::disarm_allocation_counter();
  c.world.step_to(t);
  if (c.recorder != nullptr) memory::arm_allocation_counter();
}

// The control thread: boot, then one cycle per period of virtual time.
void control_thread(void* arg) {
  auto& c = *static_cast<SimContext*>(arg);
  c.world.boot(*c.config, *c.scenario, 0, ControlLoop::path_start(*c.config));
  ControlIo io;
  io.clock = &c.clock;
  StallingStopwatch stopwatch(c.stopwatch);
  io.stopwatch = &stopwatch;
  canlog::LoggingCanPort logged(c.world.can_port(), c.clock, g_can_log);
  SimDepthCamera* depth = c.world.depth_camera();
  if (depth != nullptr) depth->set_recorder(c.recorder);
  const wiring::CellDevices cell{
      c.canlog != nullptr ? static_cast<hal::CanPort*>(&logged) : &c.world.can_port(), depth,
      &c.world.skeleton_sensor(), &c.world.enabling_input(), &c.world.estop_input()};
  std::string error;
  // Every device is the cell's: nothing here can fail.
  wiring::wire_devices(*c.config, &cell, wiring::Backends::kAllSimulated, c.clock, io, error);
  const Eigen::Isometry3d base_from_camera = base_from_kinect(c.config->camera.mount);
  c.loop.boot(*c.config, io, platform::control_storage());
  c.loop.command(SupervisorEvent::kStart);
  c.previous_q = c.world.true_arm_q();
  c.previous_qd_cmd = JointVector::Zero();

  const TimeNs period = c.config->loop.period_ns;
  const auto cycles = static_cast<std::uint64_t>(from_seconds(c.scenario->duration_s) / period);
  const std::uint64_t before = memory::counted_allocations();
  const TimeNs wall_start = c.stopwatch.ticks_ns();
  memory::arm_allocation_counter();
  bool killed = false;  // a killed master never comes back
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const TimeNs intended = static_cast<TimeNs>(k) * period;
    c.clock.sleep_until(intended);
    step_world(c, intended);
    killed = killed || fault_active(*c.scenario, FaultKind::kMasterKilled, intended);
    if (!killed) {
      if (depth != nullptr) release_perception(c, intended);
      if (k + 1 == cycles) c.loop.command(SupervisorEvent::kStop);
      if (fault_active(*c.scenario, FaultKind::kOverrunBurst, intended)) {
        stopwatch.stall_next_cycle(period + period / 2);
      }
      c.loop.run_cycle(intended);
    }
    account_truth(c);
    if (!killed && depth != nullptr) perceive(c, *depth, base_from_camera, intended);
    drain_telemetry(c);
    if (c.observer != nullptr) c.observer->after_cycle(k, intended, !killed, c.loop, c.world);
  }
  memory::disarm_allocation_counter();
  c.wall_ns = c.stopwatch.ticks_ns() - wall_start;
  c.allocations = memory::counted_allocations() - before;
}

// Only the per-run fields are reset; the loop and the world re-initialise themselves at boot.
// No outputs: the caller attaches its files.
void reset_context(SimContext& context, const Config& config, const Scenario& scenario) {
  context.hash = kHashSeed;
  context.true_separation_m = -1.0;
  context.true_min_separation_m = 1e9;
  context.under_dmin_ns = 0;
  context.contacts = context.robot_caused = context.human_caused = context.braking = 0;
  context.allocations = 0;
  for (report::ErrorHistogram& h : context.joint_error) h.clear();
  for (report::ErrorHistogram& h : context.group_error) h.clear();
  context.joint_visible.fill(0);
  context.frames_with_person = context.frames_detected = 0;
  context.recorder = nullptr;
  context.observer = nullptr;
  context.non_finite_records = 0;
  context.perception_visible_at = 0;
  context.wall_ns = 0;
  context.clock.reset();
  context.config = &config;
  context.scenario = &scenario;
  context.csv = nullptr;
  context.canlog = nullptr;
}

SimContext& sim_context() {
  static SimContext context;  // big (the cell); static like the rest of the real-time state
  return context;
}

}  // namespace

// The progress the same arm makes in the same time in the same cell without its people: the
// scenario run again, people removed, everything else (config, camera, sensor model, faults,
// duration) as it was, through the same code path. It runs after the run it is the reference
// of, whose figures and telemetry hash are taken by then; it writes no file, and the next run
// re-initialises the loop and the cell at boot as after any run. A scenario without people is
// its own reference (the lockstep run is deterministic: SimRunner tests).
Scenario empty_cell(const Scenario& scenario) {
  Scenario empty = scenario;
  empty.scripted_humans.clear();
  empty.recorded_humans.clear();
  empty.seed = kEmptyCellSeed;
  return empty;
}

double run_empty_cell(const Config& config, const Scenario& empty, std::string& error) {
  SimContext& context = sim_context();
  reset_context(context, config, empty);
  memory::PaintedStack stack(config.rt.stack_bytes);
  if (!stack.run(control_thread, &context, error)) return -1.0;
  return context.loop.statistics().path_progress_m;
}

namespace {

double empty_cell_progress(const Config& config, const Scenario& scenario, double progress_m,
                           std::string& error) {
  if (scenario.scripted_humans.empty() && scenario.recorded_humans.empty()) return progress_m;
  return run_empty_cell(config, empty_cell(scenario), error);
}

// throughput_ratio: progress over the empty cell's (1 when neither moved, e.g. a drive that
// never enables; a ratio of nothing to nothing costs no production).
double throughput_ratio(double progress_m, double empty_progress_m) {
  if (empty_progress_m <= 0.0) return progress_m <= 0.0 ? 1.0 : report::RunReport::kNoThroughput;
  return progress_m / empty_progress_m;
}

}  // namespace

SimRun run_scenario(const Config& config, const Scenario& scenario, const SimOutputs& outputs) {
  SimRun run;
  report::TelemetryCsvWriter csv;
  if (!outputs.telemetry_csv.empty() && !csv.open(outputs.telemetry_csv)) {
    run.error = outputs.telemetry_csv + ": cannot write the telemetry file";
    return run;
  }
  SimContext& context = sim_context();
  reset_context(context, config, scenario);
  std::optional<FakenectWriter> recorder;
  if (!outputs.record_dir.empty()) {
    if (!uses_depth_camera(config, scenario)) {
      run.error = "--record needs the depth camera (the scenario's [sensor] camera = \"depth\")";
      return run;
    }
    recorder.emplace(outputs.record_dir);
    if (!recorder->ok()) {
      run.error = recorder->error();
      return run;
    }
    context.recorder = &*recorder;
  }
  context.csv = csv.is_open() ? &csv : nullptr;
  context.observer = outputs.observer;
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
  run.report.non_finite_records = context.non_finite_records;
  run.report.true_min_separation_m = context.true_min_separation_m < 1e8
                                         ? context.true_min_separation_m
                                         : report::RunReport::kNoSeparation;
  run.report.time_under_dmin_s = to_seconds(context.under_dmin_ns);
  run.report.contacts = context.contacts;
  run.report.robot_caused_violations = context.robot_caused;
  run.report.human_caused_violations = context.human_caused;
  run.report.braking_violations = context.braking;
  run.report.sim_time_s =
      to_seconds(static_cast<TimeNs>(run.report.cycles) * config.loop.period_ns);
  run.report.wall_time_s = to_seconds(context.wall_ns);
  run.report.realtime_factor =
      context.wall_ns > 0 ? run.report.sim_time_s / run.report.wall_time_s : 0.0;
  const LatencySpec latency = sensor_latency(scenario.sensor, uses_depth_camera(config, scenario));
  run.report.sensor_latency_ms = static_cast<double>(latency.mean_ns) / 1e6;
  run.report.sensor_latency_jitter_ms = static_cast<double>(latency.jitter_ns) / 1e6;
  if (uses_depth_camera(config, scenario)) {
    run.report.camera = scenario.sensor.resolution == KinectResolution::k320x240
                            ? "sim_depth 320x240"
                            : "sim_depth 640x480";
    run.report.person_frames = context.frames_with_person;
    run.report.person_frames_detected = context.frames_detected;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      run.report.skeleton_error_mm[j] = context.joint_error[j].mean_mm();
      run.report.skeleton_error_median_mm[j] = context.joint_error[j].median_mm();
      run.report.skeleton_visible_share[j] = context.frames_detected > 0
                                                 ? static_cast<double>(context.joint_visible[j]) /
                                                       static_cast<double>(context.frames_detected)
                                                 : 0.0;
    }
    for (std::size_t g = 0; g < report::kJointGroupCount; ++g) {
      run.report.skeleton_group_error[g] = {context.group_error[g].mean_mm(),
                                            context.group_error[g].median_mm()};
    }
    if (recorder && !recorder->ok()) {
      run.error = recorder->error();
      return run;
    }
  }
  if (outputs.empty_cell_reference) {
    // Last: the reference run re-uses the loop and the cell this report was collected from.
    run.report.empty_cell_progress_m =
        outputs.empty_cell_progress_m >= 0.0
            ? outputs.empty_cell_progress_m
            : empty_cell_progress(config, scenario, run.report.path_progress_m, run.error);
    if (!run.error.empty()) return run;
    run.report.throughput_ratio =
        throughput_ratio(run.report.path_progress_m, run.report.empty_cell_progress_m);
  }
  run.ok = true;
  return run;
}

}  // namespace aca::sim
