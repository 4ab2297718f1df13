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
};

}  // namespace aca
