#pragma once
// Configuration of the CAN bus and the six CiA 402 drives.
// Owned by the drives module; filled in by platform/config/drive_config_reader.cpp.
#include <array>
#include <cstdint>

#include "firmware/common/arm.hpp"

namespace aca {

enum class CanBackend : std::uint8_t { kSim, kSocketCan };

struct CanBusConfig {
  CanBackend backend = CanBackend::kSim;
  std::array<char, 16> interface{'c', 'a', 'n', '0'};  // SocketCAN interface name
  std::uint32_t bitrate_bps = 1'000'000;
  std::array<std::uint8_t, kArmJoints> node_ids{1, 2, 3, 4, 5, 6};
  double heartbeat_period_s = 0.1;  // drives' heartbeat producer time
};

struct DriveConfig {
  CanBusConfig bus;
};

}  // namespace aca
