#pragma once
// The fault campaign (issue 18 part 4, docs/reliability.md): every fault kind injected in every
// phase of a run (booting, idle, tracking, avoiding, returning), each as its own lockstep run of
// the simulated cell, and for each the cycle of the fault's first evidence, the cycle the stop
// went out, the final state and the arm's stopping distance at the tool.
//
// The phases' moments come from a fault-free reference run of the same scenario (the first
// cycle each phase is seen in, a little later), so the table says which phase each fault really
// hit. The evidence is read from the loop's inputs as the loop saw them, not from the
// supervisor's decision: the camera's status turning stalled, a measurement with a NaN joint, the
// drive master's latched fault, the overrun count reaching loop.overrun_stop_cycles, and for a
// killed master the drives' own heartbeat consumer running out.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/control/config.hpp"
#include "platform/sim/scenario.hpp"

namespace aca::campaign {

enum class Phase : std::uint8_t { kBooting, kIdle, kTracking, kAvoiding, kReturning };
inline constexpr int kPhaseCount = 5;
const char* to_string(Phase p);

// The fault kinds of the campaign, in the table's order.
std::vector<sim::FaultKind> campaign_kinds();
std::vector<Phase> campaign_phases();

struct PhaseMoments {
  double t_s[kPhaseCount] = {-1, -1, -1, -1, -1};  // injection time per phase (< 0: not found)
};

struct CaseResult {
  sim::FaultKind kind = sim::FaultKind::kSensorDropout;
  Phase phase = Phase::kBooting;
  double inject_s = 0;
  std::string camera;  // the run's camera path
  std::string seen;    // the controller's state at the injection (the phase as it was)
  std::int64_t inject_cycle = -1;
  std::int64_t evidence_cycle = -1;  // -1: the fault left no evidence
  std::int64_t stop_cycle = -1;      // the cycle whose output carried the stop (-1: none)
  std::int64_t reaction_cycles = -1;
  std::string final_state;  // before the scenario's own end; master_killed: the drives'
  std::string stop_reason;
  double stop_distance_m = -1;  // tool path from the evidence to standstill (-1: not stopped)
  double stop_time_s = -1;      // evidence to standstill
  std::string note;
  bool ok = false;  // reaction <= 1 cycle (or no evidence and no motion) and not in RUN
};

struct Campaign {
  bool ok = false;
  std::string error;
  PhaseMoments moments;
  std::vector<CaseResult> rows;
};

// Runs the scenario once without faults to find the phases, then every kind x phase. The
// scenario's own faults are ignored; its people, camera and config are the campaign's.
Campaign run_campaign(const Config& config, const sim::Scenario& scenario,
                      const std::vector<sim::FaultKind>& kinds, const std::vector<Phase>& phases);

void write_markdown(std::FILE* out, const Campaign& c);

}  // namespace aca::campaign
