#pragma once
// The SDO transfers that configure one drive for CSP at boot, in order (CiA 301 PDO mapping
// procedure: invalidate the PDO, clear its mapping, write the entries, set the count, validate).
// Uploads check the drive: device type 0x1000 must be a CiA 402 device and the mode display
// 0x6061 must read back CSP.
#include <array>
#include <cstdint>

#include "firmware/drives/object_dictionary.hpp"
#include "firmware/drives/sdo.hpp"

namespace aca::canopen {

inline constexpr int kBootSteps = 19;

struct BootStep {
  SdoRequest request;
  // For uploads: the check on the value read (value & mask) == expect.
  std::uint32_t expect_mask = 0;
  std::uint32_t expect = 0;
};

using BootPlan = std::array<BootStep, kBootSteps>;

// heartbeat_ms: producer time for 0x1017; following_error_counts: window for 0x6065.
BootPlan make_boot_plan(std::uint8_t node, std::uint16_t heartbeat_ms,
                        std::uint32_t following_error_counts);

}  // namespace aca::canopen
