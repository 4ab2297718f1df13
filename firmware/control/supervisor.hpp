#pragma once
// The supervisor: the controller's top-level state machine. Every transition has a reason code
// and is recorded. The transition table is data (kTransitions in supervisor.cpp): an event not
// listed for the current state changes nothing.
//
//   BOOT --boot_complete--> READY --start (drives enabled)--> RUN
//   RUN --stop / camera lost / camera stalled / deadline missed / bad input--> SAFE_STOP
//   SAFE_STOP --resume (explicit)--> RUN
//   any --drive fault / heartbeat lost / bus-off / following error / boot timeout--> FAULT
//   FAULT --fault_reset (explicit)--> READY
//   any --e-stop pressed, or an enabling or e-stop input lost (a broken channel)--> FAULT
//   RUN --enabling released--> SAFE_STOP
#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace aca {

enum class SupervisorState : std::uint8_t { kBoot, kReady, kRun, kSafeStop, kFault };

enum class SupervisorEvent : std::uint8_t {
  kBootComplete,
  kStart,
  kStop,            // operator or end of scenario
  kCameraLost,      // no device
  kCameraStalled,   // no new frame within the stall timeout
  kDeadlineMissed,  // consecutive cycle overruns
  kInvalidInput,    // input the estimator cannot use (e.g. non-finite drive feedback)
  kResume,
  kDriveFault,
  kHeartbeatLost,
  kBusOff,
  kFollowingError,
  kDriveBootTimeout,
  kFaultReset,
  kEmergencyStop,     // the e-stop input pressed
  kEnablingReleased,  // the enabling input let go
  kSafetyInputLost,   // an enabling or e-stop input not confirmed within its timeout
  kCount,
};

const char* to_string(SupervisorState s);
const char* to_string(SupervisorEvent e);

struct SupervisorTransition {
  TimeNs time = 0;
  std::uint64_t cycle = 0;
  SupervisorState from = SupervisorState::kBoot;
  SupervisorState to = SupervisorState::kBoot;
  SupervisorEvent reason = SupervisorEvent::kBootComplete;
};

class Supervisor {
 public:
  static constexpr int kLogCapacity = 64;

  SupervisorState state() const { return state_; }
  // Applies an event; returns true when it caused a transition.
  bool handle(SupervisorEvent event, TimeNs now, std::uint64_t cycle);

  // Whether the drives may follow set-points (RUN only); everywhere else they hold or quick-stop.
  bool motion_allowed() const { return state_ == SupervisorState::kRun; }
  bool quick_stop_required() const {
    return state_ == SupervisorState::kSafeStop || state_ == SupervisorState::kFault;
  }

  // The reason of the most recent transition into SAFE_STOP or FAULT, if any.
  bool has_stop_reason() const { return has_stop_reason_; }
  SupervisorEvent stop_reason() const { return stop_reason_; }

  // Transitions in order; when more than kLogCapacity happened the oldest are overwritten.
  int transition_count() const { return transition_count_; }
  const SupervisorTransition& transition(int i) const;  // 0 = oldest kept

 private:
  SupervisorState state_ = SupervisorState::kBoot;
  bool has_stop_reason_ = false;
  SupervisorEvent stop_reason_ = SupervisorEvent::kStop;
  std::array<SupervisorTransition, kLogCapacity> log_{};
  int transition_count_ = 0;
};

}  // namespace aca
