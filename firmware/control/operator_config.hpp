#pragma once
// The operator interface's configuration ([operator]): where `aca ctl` finds the controller, who
// may use it, the status page's port, and the speed mode motion starts in. Plain fixed-size
// data (the firmware's config is allocation-free); filled in by
// platform/config/operator_config_reader.cpp.
#include <array>
#include <cstdint>

namespace aca {

// ISO 10218-1 5.6 reduced speed: at most 250 mm/s at the tool centre point.
inline constexpr double kIsoReducedSpeedMps = 0.25;

struct OperatorConfig {
  // Unix domain socket of `aca ctl` (sun_path holds 108 bytes with its terminator); "": none.
  std::array<char, 108> socket_path{};
  // Group that may use the socket besides root and the controller's own user ("": none).
  std::array<char, 32> socket_group{};
  std::uint16_t status_port = 0;  // status page on 127.0.0.1; 0 = off
  bool start_at_boot = true;  // start as soon as the drives are enabled, without `aca ctl start`
  bool reduced_speed_at_start = false;             // motion starts in reduced speed
  double reduced_speed_mps = kIsoReducedSpeedMps;  // the TCP's limit in reduced speed
  // Not a key: set by `aca run` when the cell needs a commissioning record and has no valid one
  // (docs/commissioning.md). The loop then starts in reduced speed and refuses to leave it.
  bool full_speed_locked = false;
};

// Where the enabling and e-stop inputs come from (hal/digital_input.hpp).
enum class InputBackend : std::uint8_t {
  kNone,       // no inputs: the arm runs without them (the lockstep sim, a bench)
  kSim,        // the simulated cell's safety relay (scenario faults press and release it)
  kSocketCan,  // a safety relay's status message on a SocketCAN interface
};

// The safety relay's CAN message: byte 0 carries one bit per input, 1 = the state that allows
// motion (enabling held, e-stop released: a dead relay or a cut wire reads as a stop).
struct SafetyInputsConfig {
  InputBackend backend = InputBackend::kNone;
  std::array<char, 16> interface { 'c', 'a', 'n', '0' };
  std::uint32_t can_id = 0x1A0;  // 11-bit id of the relay's status message
  int enabling_bit = 0;
  int estop_bit = 1;
  double timeout_s = 0.1;  // an input not confirmed for this long is lost (FAULT)
};

}  // namespace aca
