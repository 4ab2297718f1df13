#pragma once
// CAN bus load of the cyclic traffic, for config validation: SYNC + one RPDO and one TPDO per
// drive every cycle, plus the drives' heartbeats.
#include "core/time.hpp"
#include "firmware/drives/drive_config.hpp"

namespace aca {

// Worst-case bits on the wire of one classic CAN frame with an 11-bit id and dlc data bytes,
// bit stuffing included (Davis et al., "CAN schedulability analysis revisited", 2007:
// 55 + 10 * dlc bits for standard frames).
constexpr int can_frame_bits_worst_case(int dlc) {
  return 55 + 10 * dlc;
}

// Bytes of the cyclic PDOs (CiA 402 CSP, firmware/drives/pdo.hpp): RPDO controlword + target
// position, TPDO statusword + position actual (velocity actual does not fit in the same 8 bytes).
inline constexpr int kRpdoBytes = 6;
inline constexpr int kTpdoBytes = 6;

// Fraction of the bus's capacity the cyclic traffic uses (1.0 = saturated).
double cyclic_bus_load(const CanBusConfig& bus, TimeNs period_ns);

}  // namespace aca
