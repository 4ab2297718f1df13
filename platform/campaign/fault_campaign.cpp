#include "platform/campaign/fault_campaign.hpp"

#include <algorithm>
#include <array>

#include "firmware/control/input_checks.hpp"
#include "firmware/robot/kinematics.hpp"
#include "firmware/safety/rule_table.hpp"
#include "platform/sim/sim_runner.hpp"
#include "platform/sim/sim_world.hpp"

namespace aca::campaign {
namespace {

using sim::FaultKind;

// What the reference run records per cycle to place the phases.
struct RefCycle {
  SupervisorState state = SupervisorState::kBoot;
  bool enabled = false;  // all six drives in operation enabled
  bool present = false;  // somebody in the cell (truth)
  bool tracked = false;
  AvoidAction action = AvoidAction::kContinue;
  double separation_m = -1;  // the controller's estimate (< 0: nobody tracked)
};

class ReferenceProbe final : public sim::CycleObserver {
 public:
  explicit ReferenceProbe(std::size_t cycles) : cycles_(cycles) {}  // sized before the run
  void after_cycle(std::uint64_t k, TimeNs, bool, const ControlLoop& loop,
                   const sim::SimWorld& world) override {
    if (k >= cycles_.size()) return;
    RefCycle& r = cycles_[k];
    r.state = loop.supervisor().state();
    r.enabled = loop.drives() != nullptr && loop.drives()->feedback().all_enabled;
    for (int i = 0; i < world.human_count(); ++i) r.present = r.present || world.human(i).present;
    r.tracked = loop.last_cycle().human.tracked;
    r.action = static_cast<AvoidAction>(loop.last_cycle().action);
    r.separation_m = loop.last_cycle().human.min_separation_m;
  }
  const std::vector<RefCycle>& cycles() const { return cycles_; }

 private:
  std::vector<RefCycle> cycles_;
};

// The first cycle at or after `from` that satisfies pred (-1: none).
template <typename Pred>
std::int64_t first_cycle(const std::vector<RefCycle>& c, std::int64_t from, Pred pred) {
  for (auto k = static_cast<std::size_t>(std::max<std::int64_t>(from, 0)); k < c.size(); ++k) {
    if (pred(c[k])) return static_cast<std::int64_t>(k);
  }
  return -1;
}

// `lead` cycles after the phase began, if it still holds then (so the fault hits the phase
// settled), else the phase's first cycle.
template <typename Pred>
std::int64_t settled(const std::vector<RefCycle>& c, std::int64_t first, std::int64_t lead,
                     Pred pred) {
  if (first < 0) return -1;
  const std::int64_t later = first + lead;
  return later < static_cast<std::int64_t>(c.size()) && pred(c[static_cast<std::size_t>(later)])
             ? later
             : first;
}

PhaseMoments place_phases(const std::vector<RefCycle>& c, double period_s) {
  const auto in_run = [](const RefCycle& r) { return r.state == SupervisorState::kRun; };
  const auto enabled = first_cycle(c, 0, [](const RefCycle& r) { return r.enabled; });
  const std::int64_t booting = enabled > 0 ? enabled / 2 : -1;
  const auto idle_pred = [&](const RefCycle& r) { return in_run(r) && !r.present; };
  const std::int64_t idle = settled(c, first_cycle(c, 0, idle_pred), 60, idle_pred);
  const auto tracking_pred = [&](const RefCycle& r) {
    return in_run(r) && r.tracked && r.action == AvoidAction::kContinue;
  };
  // The rule table goes on only while the estimate is young and its protective distance small
  // (in this cell S_p soon exceeds a standing person's separation): a few cycles in.
  const std::int64_t tracking = settled(c, first_cycle(c, 0, tracking_pred), 5, tracking_pred);
  const auto avoiding_pred = [&](const RefCycle& r) {
    return in_run(r) && r.action != AvoidAction::kContinue && r.action != AvoidAction::kReturn;
  };
  const std::int64_t avoid_first = first_cycle(c, 0, avoiding_pred);
  // Avoiding: where the person comes closest while the arm moves away or around him (the
  // hardest stop; the rule table's own stop holds the arm already).
  // Returning: the rule table's return to the old path, once the person left the cell.
  const auto gone = first_cycle(c, std::max<std::int64_t>(avoid_first, 0),
                                [&](const RefCycle& r) { return in_run(r) && !r.present; });
  const auto end = static_cast<std::size_t>(gone >= 0 ? gone : static_cast<std::int64_t>(c.size()));
  std::int64_t avoiding = -1;
  for (auto k = static_cast<std::size_t>(std::max<std::int64_t>(avoid_first, 0)); k < end; ++k) {
    if (!avoiding_pred(c[k]) || c[k].action == AvoidAction::kStop || c[k].separation_m < 0) {
      continue;
    }
    if (avoiding < 0 || c[k].separation_m < c[static_cast<std::size_t>(avoiding)].separation_m) {
      avoiding = static_cast<std::int64_t>(k);
    }
  }
  const std::int64_t returning = first_cycle(
      c, gone, [&](const RefCycle& r) { return in_run(r) && r.action == AvoidAction::kReturn; });
  PhaseMoments m;
  const std::int64_t k[kPhaseCount] = {booting, idle, tracking, avoiding,
                                       returning >= 0 ? returning : gone};
  for (int p = 0; p < kPhaseCount; ++p) {
    m.t_s[p] = k[p] >= 0 ? static_cast<double>(k[p]) * period_s : -1.0;
  }
  return m;
}

// One fault run's probe: evidence, stop and the tool's travel, all from what the loop and the
// cell expose after each cycle (no allocation: it runs with the counter armed).
class FaultProbe final : public sim::CycleObserver {
 public:
  FaultProbe(FaultKind kind, TimeNs inject_ns, int overrun_limit)
      : kind_(kind), inject_ns_(inject_ns), overrun_limit_(overrun_limit) {}

  void after_cycle(std::uint64_t k, TimeNs t, bool loop_ran, const ControlLoop& loop,
                   const sim::SimWorld& world) override {
    const auto cycle = static_cast<std::int64_t>(k);
    const Eigen::Vector3d tool = flange_pose(loop.robot(), world.true_arm_q()).translation();
    if (inject_cycle_ >= 0 && has_tool_) {
      const double step = (tool - last_tool_).norm();
      travel_since_inject_m_ += step;
      if (evidence_ >= 0) distance_m_ += step;
      // Standstill: under 1 mm/s of tool speed.
      if (evidence_ >= 0 && step > 1e-3 * to_seconds(t - last_t_)) moving_until_ = t;
    }
    last_tool_ = tool;
    last_t_ = t;
    has_tool_ = true;
    if (t < inject_ns_) {
      // The phase as it was just before the injection (its own cycle may already react).
      seen_ = loop.supervisor().state();
      seen_action_ = static_cast<AvoidAction>(loop.last_cycle().action);
      overruns_before_ = loop.timing().overruns;
      if (kind_ == FaultKind::kDriveRefusesEnable) enable_dropped(loop);
      return;
    }
    if (inject_cycle_ < 0) inject_cycle_ = cycle;
    if (evidence_ < 0 && has_evidence(t, loop_ran, loop, world)) {
      evidence_ = cycle;
      evidence_t_ = t;
      moving_until_ = t;
    }
    if (evidence_ >= 0 && stop_ < 0 && stopped(loop_ran, loop, world)) stop_ = cycle;
    if (loop_ran) {
      before_end_state_ = last_state_;
      before_end_reason_ = last_reason_;
      last_state_ = loop.supervisor().state();
      const Supervisor& sv = loop.supervisor();
      last_reason_ = sv.has_stop_reason() ? to_string(sv.stop_reason()) : "";
    }
  }

  std::int64_t inject_cycle_ = -1, evidence_ = -1, stop_ = -1;
  TimeNs evidence_t_ = -1, moving_until_ = -1;
  double distance_m_ = 0;
  double travel_since_inject_m_ = 0;
  const char* last_reason_ = "";
  const char* before_end_reason_ = "";
  SupervisorState seen_ = SupervisorState::kBoot;
  AvoidAction seen_action_ = AvoidAction::kContinue;
  SupervisorState last_state_ = SupervisorState::kBoot, before_end_state_ = SupervisorState::kBoot;

 private:
  bool has_evidence(TimeNs t, bool loop_ran, const ControlLoop& loop, const sim::SimWorld& world) {
    switch (kind_) {
      case FaultKind::kSensorDropout:
      case FaultKind::kFrozenFrames:
      case FaultKind::kBlankFrames:
      case FaultKind::kPerceptionHang:
        return loop.last_cycle().camera_status != hal::CameraStatus::kStreaming;
      case FaultKind::kNanJoint:
        return loop.last_cycle().new_measurement &&
               !seen_joints_finite(loop.last_cycle().measurement);
      case FaultKind::kOverrunBurst:
        return overrun_limit_ > 0 && loop.timing().overruns - overruns_before_ >=
                                         static_cast<std::uint64_t>(overrun_limit_);
      case FaultKind::kMasterKilled:
        return !loop_ran && master_deadline_passed(t, world);
      case FaultKind::kDriveRefusesEnable:
        // Already enabled: the first TPDO out of operation enabled (STO opened). Not yet: only
        // the transition timeout tells a refusal from a slow drive.
        return drive_fault_latched(loop) || enable_dropped(loop);
      default:  // the drive side: the master latches in the receive whose frames carry it
        return drive_fault_latched(loop);
    }
  }

  static bool drive_fault_latched(const ControlLoop& loop) {
    return loop.drives() != nullptr &&
           loop.drives()->feedback().fault.kind != DriveFaultKind::kNone;
  }

  // A joint whose TPDOs said operation enabled since the injection's cycle and now say switch
  // on disabled (the master's decoded statusword: the loop's input, not its verdict).
  bool enable_dropped(const ControlLoop& loop) {
    if (loop.drives() == nullptr) return false;
    bool dropped = false;
    for (int j = 0; j < kArmJoints; ++j) {
      const cia402::State s = loop.drives()->feedback().joints[static_cast<std::size_t>(j)].state;
      auto& was = was_enabled_[static_cast<std::size_t>(j)];
      dropped = dropped || (was && s == cia402::State::kSwitchOnDisabled);
      was = was || s == cia402::State::kOperationEnabled;
    }
    return dropped;
  }

  static bool master_deadline_passed(TimeNs t, const sim::SimWorld& world) {
    for (int j = 0; j < kArmJoints; ++j) {
      const TimeNs d = world.drive(j).master_lost_deadline();
      if (d >= 0 && t >= d) return true;
    }
    return false;
  }

  // The stop is out: FAULT's quick-stop latch on the SYNC, SAFE_STOP's hold (the command is the
  // measured position), or, with the master dead, every drive out of operation enabled.
  static bool stopped(bool loop_ran, const ControlLoop& loop, const sim::SimWorld& world) {
    if (!loop_ran) {
      for (int j = 0; j < kArmJoints; ++j) {
        if (world.drive(j).state() == cia402::State::kOperationEnabled) return false;
      }
      return true;
    }
    const SupervisorState s = loop.supervisor().state();
    if (s == SupervisorState::kFault) return loop.drives()->feedback().quick_stop;
    // SAFE_STOP holds the arm; so do BOOT and READY (no start yet: the command is the measured
    // position, and the start waits).
    if (s == SupervisorState::kRun) return false;
    return loop.last_cycle().q_cmd_rad == loop.last_cycle().q_meas_rad;
  }

  FaultKind kind_;
  TimeNs inject_ns_;
  int overrun_limit_;
  std::uint64_t overruns_before_ = 0;
  std::array<bool, kArmJoints> was_enabled_{};
  Eigen::Vector3d last_tool_ = Eigen::Vector3d::Zero();
  TimeNs last_t_ = 0;
  bool has_tool_ = false;
};

// Each run goes on this long after the injection (stall timeout + latency + stop, with room);
// a NaN joint needs a measured skeleton, so its run goes on until the reference run's next
// tracked person has been in view as long.
double run_length_s(FaultKind kind, double inject_s, const std::vector<RefCycle>& ref,
                    double period_s) {
  constexpr double kAfterS = 2.5;
  if (kind != FaultKind::kNanJoint) return inject_s + kAfterS;
  const auto from = static_cast<std::int64_t>(inject_s / period_s);
  const std::int64_t tracked = first_cycle(ref, from, [](const RefCycle& r) { return r.tracked; });
  const double seen_s = tracked >= 0 ? static_cast<double>(tracked) * period_s : inject_s;
  return std::max(inject_s, seen_s) + kAfterS;
}

// "drives: 6x quick stop active", state by state in joint order.
std::string drives_state(const sim::SimWorld& world) {
  std::string s = "drives:";
  for (int j = 0; j < kArmJoints;) {
    const cia402::State state = world.drive(j).state();
    int n = 0;
    while (j < kArmJoints && world.drive(j).state() == state) ++j, ++n;
    s += (s.size() > 7 ? ", " : " ") + std::to_string(n) + "x " + cia402::state_name(state);
  }
  return s;
}

// After the run: the drives of a killed master, read from the cell the runner left behind.
class EndProbe final : public sim::CycleObserver {
 public:
  void after_cycle(std::uint64_t, TimeNs, bool, const ControlLoop&,
                   const sim::SimWorld& world) override {
    world_ = &world;
  }
  const sim::SimWorld* world_ = nullptr;
};

class BothProbes final : public sim::CycleObserver {
 public:
  BothProbes(FaultProbe& a, EndProbe& b) : a_(a), b_(b) {}
  void after_cycle(std::uint64_t k, TimeNs t, bool ran, const ControlLoop& loop,
                   const sim::SimWorld& world) override {
    a_.after_cycle(k, t, ran, loop, world);
    b_.after_cycle(k, t, ran, loop, world);
  }

 private:
  FaultProbe& a_;
  EndProbe& b_;
};

std::string seen_text(SupervisorState s, AvoidAction a) {
  std::string text = to_string(s);
  if (s == SupervisorState::kRun) text += std::string(", ") + action_name(a);
  return text;
}

CaseResult run_case(const Config& base, const sim::Scenario& scenario, FaultKind kind, Phase phase,
                    double inject_s, double length_s) {
  CaseResult r;
  r.kind = kind;
  r.phase = phase;
  r.inject_s = inject_s;
  Config config = base;
  // The sim only counts overruns (a replay must not depend on the host); the box's policy for
  // the run that injects them.
  if (kind == FaultKind::kOverrunBurst)
    config.loop.overrun_stop_cycles = LoopConfig{}.overrun_stop_cycles;
  sim::Scenario s = scenario;
  s.faults.clear();
  s.duration_s = std::min(length_s, scenario.duration_s);
  // A NaN joint has no depth counterpart: only a skeleton sensor reports joints.
  if (kind == FaultKind::kNanJoint) s.sensor.camera = sim::SimCamera::kSkeleton;
  sim::FaultSpec f;
  f.kind = kind;
  f.start_s = inject_s;
  f.target = kind == FaultKind::kNanJoint ? static_cast<int>(index(Joint::kRightWrist)) : 2;
  s.faults.push_back(f);
  FaultProbe probe(kind, from_seconds(inject_s), config.loop.overrun_stop_cycles);
  EndProbe end;
  BothProbes both(probe, end);
  sim::SimOutputs outputs;
  outputs.empty_cell_reference = false;
  outputs.observer = &both;
  const sim::SimRun run = sim::run_scenario(config, s, outputs);
  r.camera = sim::uses_depth_camera(config, s) ? "depth" : "skeleton";
  if (!run.ok) {
    r.note = run.error;
    return r;
  }
  r.seen = seen_text(probe.seen_, probe.seen_action_);
  r.inject_cycle = probe.inject_cycle_;
  r.evidence_cycle = probe.evidence_;
  r.stop_cycle = probe.stop_;
  if (probe.evidence_ >= 0 && probe.stop_ >= 0) r.reaction_cycles = probe.stop_ - probe.evidence_;
  r.final_state = kind == FaultKind::kMasterKilled && end.world_ != nullptr
                      ? drives_state(*end.world_)
                      : to_string(probe.before_end_state_);
  r.stop_reason = kind == FaultKind::kMasterKilled ? "drives: master heartbeat (0x1016)"
                                                   : probe.before_end_reason_;
  if (probe.stop_ >= 0) {
    r.stop_distance_m = probe.distance_m_;
    r.stop_time_s = to_seconds(probe.moving_until_ - probe.evidence_t_);
  }
  const bool in_run =
      r.final_state == "RUN" || r.final_state.find("operation enabled") != std::string::npos;
  const bool reacted = r.reaction_cycles >= 0 && r.reaction_cycles <= 1;
  // No evidence is acceptable only where nothing moved after the injection.
  const bool latent = probe.evidence_ < 0 && probe.travel_since_inject_m_ < 1e-3;
  r.ok = !in_run && (reacted || latent);
  if (latent) r.note = "no evidence; the arm did not move after the injection";
  if (kind == FaultKind::kMasterKilled && probe.evidence_ >= 0) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "no SYNC after the kill: the drives hold their last set-point; the tool moved "
                  "%.1f mm from the kill",
                  1e3 * probe.travel_since_inject_m_);
    r.note = text;
  }
  if (kind == FaultKind::kBusOff && probe.stop_ >= 0) {
    r.note = "quick stop latched; a bus-off port sends nothing: the drives stop on their own";
  }
  if (probe.evidence_ >= 0 && probe.seen_ != SupervisorState::kRun && r.reaction_cycles == 0 &&
      probe.stop_ == probe.evidence_ && r.final_state == "READY") {
    r.note = "the arm was held already (no start)";
  }
  return r;
}

}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kBooting:
      return "booting";
    case Phase::kIdle:
      return "idle";
    case Phase::kTracking:
      return "tracking";
    case Phase::kAvoiding:
      return "avoiding";
    case Phase::kReturning:
      return "returning";
  }
  return "?";
}

std::vector<FaultKind> campaign_kinds() {
  return {FaultKind::kSensorDropout,  FaultKind::kFrozenFrames,       FaultKind::kBlankFrames,
          FaultKind::kNanJoint,       FaultKind::kDriveFault,         FaultKind::kHeartbeatLoss,
          FaultKind::kBusOff,         FaultKind::kDriveRefusesEnable, FaultKind::kOverrunBurst,
          FaultKind::kPerceptionHang, FaultKind::kMasterKilled};
}

std::vector<Phase> campaign_phases() {
  return {Phase::kBooting, Phase::kIdle, Phase::kTracking, Phase::kAvoiding, Phase::kReturning};
}

Campaign run_campaign(const Config& config, const sim::Scenario& scenario,
                      const std::vector<FaultKind>& kinds, const std::vector<Phase>& phases) {
  Campaign c;
  sim::Scenario reference = scenario;
  reference.faults.clear();
  const TimeNs period = config.loop.period_ns;
  ReferenceProbe ref(static_cast<std::size_t>(from_seconds(reference.duration_s) / period));
  sim::SimOutputs outputs;
  outputs.empty_cell_reference = false;
  outputs.observer = &ref;
  const sim::SimRun run = sim::run_scenario(config, reference, outputs);
  if (!run.ok) {
    c.error = run.error;
    return c;
  }
  c.moments = place_phases(ref.cycles(), to_seconds(period));
  for (const FaultKind kind : kinds) {
    for (const Phase phase : phases) {
      const double t = c.moments.t_s[static_cast<int>(phase)];
      if (t < 0) {
        c.error = std::string("the scenario has no ") + to_string(phase) + " phase";
        return c;
      }
      const double length_s = run_length_s(kind, t, ref.cycles(), to_seconds(period));
      c.rows.push_back(run_case(config, scenario, kind, phase, t, length_s));
    }
  }
  c.ok = std::all_of(c.rows.begin(), c.rows.end(), [](const CaseResult& r) { return r.ok; });
  return c;
}

void write_markdown(std::FILE* out, const Campaign& c) {
  std::fprintf(out, "Phases (injection times from the fault-free reference run):");
  for (int p = 0; p < kPhaseCount; ++p) {
    std::fprintf(out, " %s %.3f s%s", to_string(static_cast<Phase>(p)), c.moments.t_s[p],
                 p + 1 < kPhaseCount ? "," : "\n\n");
  }
  std::fprintf(out,
               "| fault | phase | camera | state at injection | injected (cycle) | evidence "
               "(cycle) | stop out (cycle) | reaction (cycles) | final state | stop reason | "
               "stopping distance (mm) | evidence to standstill (ms) | ok | note |\n"
               "| --- | --- | --- | --- | ---: | ---: | ---: | ---: | --- | --- | ---: | ---: | "
               "--- | --- |\n");
  for (const CaseResult& r : c.rows) {
    const auto num = [](std::int64_t v) { return v >= 0 ? std::to_string(v) : std::string("-"); };
    char dist[32] = "-", time[32] = "-";
    if (r.stop_distance_m >= 0) std::snprintf(dist, sizeof dist, "%.1f", 1e3 * r.stop_distance_m);
    if (r.stop_time_s >= 0) std::snprintf(time, sizeof time, "%.0f", 1e3 * r.stop_time_s);
    std::fprintf(out, "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                 sim::to_string(r.kind), to_string(r.phase), r.camera.c_str(), r.seen.c_str(),
                 num(r.inject_cycle).c_str(), num(r.evidence_cycle).c_str(),
                 num(r.stop_cycle).c_str(), num(r.reaction_cycles).c_str(), r.final_state.c_str(),
                 r.stop_reason.empty() ? "-" : r.stop_reason.c_str(), dist, time,
                 r.ok ? "yes" : "**no**", r.note.c_str());
  }
}

}  // namespace aca::campaign
