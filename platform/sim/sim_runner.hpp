#pragma once
// Runs a scenario in the simulated cell: the firmware's control loop on virtual time, in lockstep
// with the cell, on a painted control-thread stack, with the allocation counter armed for the
// whole loop. Returns the run's report.
#include <cstdint>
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
  // >= 0: that reference's progress, already run (a suite's memo of empty_cell(scenario)); the
  // run does not repeat it.
  double empty_cell_progress_m = -1.0;
  CycleObserver* observer = nullptr;  // none: nullptr
};

struct SimRun {
  bool ok = false;
  std::string error;
  report::RunReport report;
};

SimRun run_scenario(const Config& config, const Scenario& scenario, const SimOutputs& outputs);

// The empty cell a run's throughput is measured against: the scenario without its people, with
// the one seed every empty cell shares (kEmptyCellSeed). Its progress does not depend on the seed
// (SimRunner test), so runs that differ only in people and seed share one reference.
inline constexpr std::uint64_t kEmptyCellSeed = 1;
Scenario empty_cell(const Scenario& scenario);

// The arm's working-path progress (m) in an empty cell, run through the same code path as any
// run; < 0 and error set when the run could not be made.
double run_empty_cell(const Config& config, const Scenario& empty, std::string& error);

}  // namespace aca::sim
