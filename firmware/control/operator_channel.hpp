#pragma once
// What the control loop and the operator interface (platform/operator, on its own thread) share,
// and all they share: a status snapshot the loop publishes every cycle through a triple buffer,
// and a mailbox of operator commands the loop drains at the start of a cycle. Both are lock-free
// and allocation-free, so the loop never waits for an operator, a socket or a browser.
#include <array>
#include <cstdint>

#include "core/arm.hpp"
#include "core/spsc_ring.hpp"
#include "core/time.hpp"
#include "core/triple_buffer.hpp"
#include "firmware/control/supervisor.hpp"
#include "firmware/drives/cia402.hpp"

namespace aca {

enum class OperatorCommand : std::uint8_t {
  kStart,
  kStop,
  kResume,
  kFaultReset,
  kReducedSpeedOn,
  kReducedSpeedOff,
};

// One cycle's view of the controller, as the operator sees it. SI units.
struct StatusSnapshot {
  std::uint64_t cycle = 0;
  TimeNs time_ns = 0;
  SupervisorState state = SupervisorState::kBoot;
  bool has_stop_reason = false;
  SupervisorEvent stop_reason = SupervisorEvent::kStop;
  // The estimated separation between the nearest person and the arm (-1: nobody seen).
  double separation_m = -1.0;
  // People the controller sees: the tracked person, plus anyone seen but not tracked.
  int people = 0;
  std::array<cia402::State, kArmJoints> drive_state{};
  double cycle_compute_us = 0.0;      // this cycle's compute time, up to its telemetry
  double cycle_compute_max_us = 0.0;  // the largest since boot
  std::uint64_t overruns = 0;
  double tcp_speed_mps = 0.0;  // measured: the flange's speed over the last cycle
  bool reduced_speed = false;
  bool full_speed_locked = false;   // no valid commissioning record: reduced speed only
  double speed_limit_mps = 0.0;     // the TCP's limit in force (0: none beyond the planner's)
  bool start_requested = false;     // a start is waiting for the drives (or the inputs)
  bool inputs_allow_motion = true;  // enabling held and e-stop released (or none wired)
};

class OperatorChannel {
 public:
  static constexpr std::size_t kCommandCapacity = 16;

  // Not thread-safe: before either side runs.
  void reset() {
    status_.reset();
    commands_.clear();
  }

  // The loop's side.
  StatusSnapshot& next_status() { return status_.back(); }
  void publish_status() { status_.publish(); }
  bool take_command(OperatorCommand& out) { return commands_.pop(out); }

  // The operator's side (one thread). nullptr before the first cycle.
  const StatusSnapshot* latest_status() { return status_.acquire(); }
  // false when the mailbox is full (the loop is not running).
  bool send(OperatorCommand command) { return commands_.push(command); }

 private:
  TripleBuffer<StatusSnapshot> status_;
  SpscRing<OperatorCommand, kCommandCapacity> commands_;
};

}  // namespace aca
