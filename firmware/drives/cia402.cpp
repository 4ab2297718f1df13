#include "firmware/drives/cia402.hpp"

namespace aca::cia402 {

namespace {

struct Pattern {
  std::uint16_t mask;
  std::uint16_t value;
  State state;
};

// CiA 402 table 30: bits 6, 5, 3, 2, 1, 0 (0x6F) or 6, 3, 2, 1, 0 (0x4F).
constexpr Pattern kPatterns[] = {
    {0x4F, 0x00, State::kNotReadyToSwitchOn},  {0x4F, 0x40, State::kSwitchOnDisabled},
    {0x6F, 0x21, State::kReadyToSwitchOn},     {0x6F, 0x23, State::kSwitchedOn},
    {0x6F, 0x27, State::kOperationEnabled},    {0x6F, 0x07, State::kQuickStopActive},
    {0x4F, 0x0F, State::kFaultReactionActive}, {0x4F, 0x08, State::kFault},
};

}  // namespace

State decode_statusword(std::uint16_t statusword) {
  for (const Pattern& p : kPatterns) {
    if ((statusword & p.mask) == p.value) return p.state;
  }
  return State::kUnknown;
}

std::uint16_t statusword_bits(State state) {
  // Voltage enabled (bit 4) is shown from ready to switch on up to quick stop.
  switch (state) {
    case State::kNotReadyToSwitchOn:
      return 0x00;
    case State::kSwitchOnDisabled:
      return 0x40;
    case State::kReadyToSwitchOn:
      return 0x31;
    case State::kSwitchedOn:
      return 0x33;
    case State::kOperationEnabled:
      return 0x37;
    case State::kQuickStopActive:
      return 0x17;
    case State::kFaultReactionActive:
      return 0x1F;
    case State::kFault:
      return 0x08;
    case State::kUnknown:
      break;
  }
  return 0x00;
}

const char* state_name(State state) {
  switch (state) {
    case State::kUnknown:
      return "unknown";
    case State::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case State::kSwitchOnDisabled:
      return "switch on disabled";
    case State::kReadyToSwitchOn:
      return "ready to switch on";
    case State::kSwitchedOn:
      return "switched on";
    case State::kOperationEnabled:
      return "operation enabled";
    case State::kQuickStopActive:
      return "quick stop active";
    case State::kFaultReactionActive:
      return "fault reaction active";
    case State::kFault:
      return "fault";
  }
  return "unknown";
}

Step step_towards(State state, Goal goal) {
  switch (goal) {
    case Goal::kQuickStop:
      // From operation enabled this is transition 11; from the lower states it goes to switch
      // on disabled (7, 10), which is just as stopped.
      if (state == State::kQuickStopActive || state == State::kSwitchOnDisabled)
        return {kCwQuickStop, true};
      return {kCwQuickStop, state == State::kFault || state == State::kFaultReactionActive};
    case Goal::kDisabled:
      return {kCwDisableVoltage, state == State::kSwitchOnDisabled};
    case Goal::kSwitchedOn:
    case Goal::kEnabled:
      break;
  }
  const bool enable = goal == Goal::kEnabled;
  switch (state) {
    case State::kSwitchOnDisabled:
      return {kCwShutdown, false};  // 2
    case State::kReadyToSwitchOn:
      return {kCwSwitchOn, false};  // 3
    case State::kSwitchedOn:
      return enable ? Step{kCwEnableOperation, false} : Step{kCwSwitchOn, true};  // 4
    case State::kOperationEnabled:
      return enable ? Step{kCwEnableOperation, true} : Step{kCwDisableOperation, false};  // 5
    case State::kQuickStopActive:
      return {kCwDisableVoltage, false};  // 12
    case State::kUnknown:
    case State::kNotReadyToSwitchOn:
    case State::kFaultReactionActive:
    case State::kFault:
      return {kCwDisableVoltage, false};
  }
  return {kCwDisableVoltage, false};
}

}  // namespace aca::cia402
