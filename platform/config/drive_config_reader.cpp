#include "platform/config/drive_config_reader.hpp"

#include <cstring>

namespace aca::config {

void read_drive_config(Section& section, DriveConfig& out) {
  Section bus = section.sub("bus");
  bus.choice("backend", out.bus.backend,
             {{"sim", CanBackend::kSim}, {"socketcan", CanBackend::kSocketCan}});
  std::string interface(out.bus.interface.data());
  bus.text("interface", interface);
  if (interface.empty() || interface.size() >= out.bus.interface.size()) {
    bus.error_at("interface", "must be 1 to 15 characters");
  } else {
    out.bus.interface.fill('\0');
    std::memcpy(out.bus.interface.data(), interface.data(), interface.size());
  }
  bus.integer_as("bitrate_bps", out.bus.bitrate_bps, 10'000, 1'000'000);
  double ids[kArmJoints];
  for (int j = 0; j < kArmJoints; ++j) ids[j] = out.bus.node_ids[static_cast<std::size_t>(j)];
  bus.reals("node_ids", ids, kArmJoints, 1, 127);
  for (int j = 0; j < kArmJoints; ++j) {
    if (ids[j] != static_cast<int>(ids[j])) bus.error_at("node_ids", "must be integers");
    out.bus.node_ids[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(ids[j]);
  }
  bus.real("heartbeat_period_s", out.bus.heartbeat_period_s, 0.01, 10.0);
  bus.finish();
}

}  // namespace aca::config
