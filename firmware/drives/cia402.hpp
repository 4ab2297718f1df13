#pragma once
// CiA 402 (IEC 61800-7-201) drive state machine as the master sees it: the statusword decoded
// by the standard masks, the controlword commands, and which command moves a drive one step
// towards the state the master wants.
#include <cstdint>

namespace aca::cia402 {

// Object dictionary entries the master uses.
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
// Position actual internal value: the encoder's increments before the drive's polarity (0x607E)
// and home offset (0x607C), which 0x6064 includes (commissioning compares the two).
inline constexpr std::uint16_t kPositionActualInternal = 0x6063;
inline constexpr std::uint16_t kFollowingErrorWindow = 0x6065;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTargetPosition = 0x607A;
inline constexpr std::int8_t kModeCsp = 8;  // cyclic synchronous position
inline constexpr std::uint16_t kDeviceProfile = 402;

enum class State : std::uint8_t {
  kUnknown,  // no statusword received yet
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

// Statusword bits (CiA 402 6.2.2, plus the CSP-specific bits 12 and 13).
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;
inline constexpr std::uint16_t kSwTargetReached = 1u << 10;
inline constexpr std::uint16_t kSwCspFollowing = 1u << 12;  // drive follows the target
inline constexpr std::uint16_t kSwCspFollowingError = 1u << 13;

State decode_statusword(std::uint16_t statusword);
// Statusword bits 0-6 a drive shows in a state (the inverse of decode, used by the simulation).
std::uint16_t statusword_bits(State state);
const char* state_name(State state);

// Controlword commands (CiA 402 table 4); fault reset acts on the rising edge of bit 7.
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwDisableOperation = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;

enum class Goal : std::uint8_t { kDisabled, kSwitchedOn, kEnabled, kQuickStop };

// The controlword that moves a drive in `state` one transition towards `goal`, and whether the
// state is already where the goal wants it. Faults are left alone: leaving kFault needs an
// explicit fault reset (never automatic).
struct Step {
  std::uint16_t controlword = kCwDisableVoltage;
  bool reached = false;
};
Step step_towards(State state, Goal goal);

}  // namespace aca::cia402
