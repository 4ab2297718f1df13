#include "firmware/control/supervisor.hpp"

namespace aca {
namespace {

using S = SupervisorState;
using E = SupervisorEvent;

constexpr std::uint8_t bit(S s) {
  return static_cast<std::uint8_t>(1u << static_cast<int>(s));
}
constexpr std::uint8_t kAnyButBoot = bit(S::kReady) | bit(S::kRun) | bit(S::kSafeStop);

struct Rule {
  std::uint8_t from_mask;
  E event;
  S to;
};

// The knowledge of the supervisor, as data. Drive-side faults latch FAULT from every state once
// the drives are up (and from BOOT for a boot timeout); camera and timing problems stop motion
// but keep the drives enabled (SAFE_STOP).
constexpr Rule kTransitions[] = {
    {bit(S::kBoot), E::kBootComplete, S::kReady},
    {bit(S::kReady), E::kStart, S::kRun},
    {bit(S::kRun), E::kStop, S::kSafeStop},
    {bit(S::kReady), E::kStop, S::kSafeStop},
    {bit(S::kRun), E::kCameraLost, S::kSafeStop},
    {bit(S::kRun), E::kCameraStalled, S::kSafeStop},
    {bit(S::kRun), E::kDeadlineMissed, S::kSafeStop},
    {bit(S::kRun), E::kInvalidInput, S::kSafeStop},
    {bit(S::kSafeStop), E::kResume, S::kRun},
    {kAnyButBoot, E::kDriveFault, S::kFault},
    {kAnyButBoot, E::kHeartbeatLost, S::kFault},
    {kAnyButBoot, E::kFollowingError, S::kFault},
    {bit(S::kBoot) | bit(S::kReady), E::kDriveBootTimeout, S::kFault},
    {bit(S::kBoot) | kAnyButBoot, E::kBusOff, S::kFault},
    {bit(S::kFault), E::kFaultReset, S::kReady},
    {kAnyButBoot, E::kEmergencyStop, S::kFault},
    {bit(S::kRun), E::kEnablingReleased, S::kSafeStop},
    {kAnyButBoot, E::kSafetyInputLost, S::kFault},
};

}  // namespace

bool Supervisor::handle(SupervisorEvent event, TimeNs now, std::uint64_t cycle) {
  for (const Rule& rule : kTransitions) {
    if (rule.event != event || (rule.from_mask & bit(state_)) == 0) continue;
    log_[static_cast<std::size_t>(transition_count_ % kLogCapacity)] = {now, cycle, state_, rule.to,
                                                                        event};
    ++transition_count_;
    state_ = rule.to;
    if (rule.to == S::kSafeStop || rule.to == S::kFault) {
      has_stop_reason_ = true;
      stop_reason_ = event;
    }
    return true;
  }
  return false;
}

const SupervisorTransition& Supervisor::transition(int i) const {
  const int first = transition_count_ > kLogCapacity ? transition_count_ - kLogCapacity : 0;
  return log_[static_cast<std::size_t>((first + i) % kLogCapacity)];
}

const char* to_string(SupervisorState s) {
  switch (s) {
    case S::kBoot:
      return "BOOT";
    case S::kReady:
      return "READY";
    case S::kRun:
      return "RUN";
    case S::kSafeStop:
      return "SAFE_STOP";
    case S::kFault:
      return "FAULT";
  }
  return "?";
}

const char* to_string(SupervisorEvent e) {
  switch (e) {
    case E::kBootComplete:
      return "boot_complete";
    case E::kStart:
      return "start";
    case E::kStop:
      return "stop_commanded";
    case E::kCameraLost:
      return "camera_lost";
    case E::kCameraStalled:
      return "camera_stalled";
    case E::kDeadlineMissed:
      return "deadline_missed";
    case E::kInvalidInput:
      return "invalid_input";
    case E::kResume:
      return "resume";
    case E::kDriveFault:
      return "drive_fault";
    case E::kHeartbeatLost:
      return "heartbeat_lost";
    case E::kBusOff:
      return "bus_off";
    case E::kFollowingError:
      return "following_error";
    case E::kDriveBootTimeout:
      return "drive_boot_timeout";
    case E::kFaultReset:
      return "fault_reset";
    case E::kEmergencyStop:
      return "emergency_stop";
    case E::kEnablingReleased:
      return "enabling_released";
    case E::kSafetyInputLost:
      return "safety_input_lost";
    case E::kCount:
      break;
  }
  return "?";
}

}  // namespace aca
