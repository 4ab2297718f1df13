#pragma once
// Runs the control loop in real time: the box's way (and `aca run` on a host). It only paces the
// loop: the control thread gets the painted stack and the RT settings; it wakes with
// clock_nanosleep(TIMER_ABSTIME) at each period boundary and counts overruns; a logger thread
// drains the telemetry ring; with a depth camera (camera.backend = freenect, or the simulated
// sim_depth Kinect) a perception thread at normal priority runs the perception task
// (firmware/control/perception_task.hpp), started before the loop and stopped after it. The
// devices come from platform/wiring; a simulated cell, when the config names simulated devices,
// is the caller's (platform/sim), stepped here before every cycle.
#include <cstdint>
#include <string>

#include "firmware/control/config.hpp"
#include "firmware/control/perception_task.hpp"
#include "platform/box/rt_settings.hpp"
#include "platform/report/run_report.hpp"
#include "platform/wiring/device_wiring.hpp"

namespace aca::box {

struct BoxOptions {
  // The run ends after duration_s (0: no limit), max_cycles cycles (0: no limit) or on SIGINT /
  // SIGTERM, whichever comes first, with the orderly shutdown's cycles after it.
  double duration_s = 0.0;
  std::uint64_t max_cycles = 0;
  bool dry_run = false;  // boot and run, but never start (drives stay disabled)
  bool use_rt = true;    // apply config.rt (SCHED_FIFO, affinity, mlockall)
  std::string telemetry_csv;
  // The telemetry file's cap (bytes; 0: none) and how many rotated files it keeps.
  std::uint64_t telemetry_max_bytes = 0;
  int telemetry_keep = 4;
  std::string canlog;  // candump -l log of every CAN frame the loop sent or received; empty: none
  // The simulated cell that serves the devices the config does not name as real; nullptr when
  // every device is real.
  wiring::PacedCell* cell = nullptr;
};

struct BoxRun {
  bool ok = false;
  std::string error;
  RtReport rt;
  std::uint64_t missed_wakeups = 0;  // periods skipped because a cycle ran past them
  bool shutdown_complete = false;    // the drives were disabled and put pre-operational
  report::RunReport report;
  const CycleTiming* timing = nullptr;  // the loop's histograms (static; valid after the run)
  const PerceptionTask* perception = nullptr;  // depth cameras: per-frame time, frame counts
};

BoxRun run_realtime(const Config& config, const BoxOptions& options);

}  // namespace aca::box
