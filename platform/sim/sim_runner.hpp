#pragma once
// Runs a scenario in the simulated cell: the firmware's control loop on virtual time, in lockstep
// with the cell, on a painted control-thread stack, with the allocation counter armed for the
// whole loop. Returns the run's report.
#include <string>

#include "firmware/control/config.hpp"
#include "platform/report/run_report.hpp"
#include "platform/sim/scenario.hpp"

namespace aca::sim {

class SimWorld;

// Called after every cycle of virtual time on the control thread, with the allocation counter
// armed (so it must not allocate): the fault campaign's probe (platform/campaign). loop_ran is
// false while a master_killed fault has stopped the controller (the cell still steps).
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  virtual void after_cycle(std::uint64_t cycle, TimeNs t, bool loop_ran, const ControlLoop& loop,
                           const SimWorld& world) = 0;
};

struct SimOutputs {
  std::string telemetry_csv;  // empty: none
  std::string canlog;         // candump -l log of every CAN frame; empty: none
  std::string record_dir;     // depth runs: every frame as a fakenect recording; empty: none
  // Run the scenario once more without its people for the report's throughput_ratio (about
  // doubles the wall time of a run with people); false: throughput_ratio stays kNoThroughput.
  bool empty_cell_reference = true;
  CycleObserver* observer = nullptr;  // none: nullptr
};

struct SimRun {
  bool ok = false;
  std::string error;
  report::RunReport report;
};

SimRun run_scenario(const Config& config, const Scenario& scenario, const SimOutputs& outputs);

}  // namespace aca::sim
