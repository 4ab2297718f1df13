#include "firmware/drives/bus_load.hpp"

namespace aca {

double cyclic_bus_load(const CanBusConfig& bus, TimeNs period_ns) {
  const double drives = static_cast<double>(bus.node_ids.size());
  const double bits_per_cycle =
      can_frame_bits_worst_case(0) +
      drives * (can_frame_bits_worst_case(kRpdoBytes) + can_frame_bits_worst_case(kTpdoBytes));
  const double period_s = to_seconds(period_ns);
  const double heartbeat_bits_per_s =
      drives * can_frame_bits_worst_case(1) / bus.heartbeat_period_s;
  const double bits_per_s = bits_per_cycle / period_s + heartbeat_bits_per_s;
  return bits_per_s / static_cast<double>(bus.bitrate_bps);
}

}  // namespace aca
