#pragma once
// The SDO transfers that configure one drive for CSP at boot, in order (CiA 301 PDO mapping
// procedure: invalidate the PDO, clear its mapping, write the entries, set the count, validate).
// Uploads check the drive: device type 0x1000 must be a CiA 402 device, its identity 0x1018 the
// configured vendor and product (else kIdentityMismatch, before anything is written), and the
// mode display 0x6061 must read back CSP. The device name 0x1008 is read (a segmented upload:
// longer than 4 bytes) for the record. The drive is made to watch the master's heartbeat
// (0x1016) and to quick-stop when it misses it (0x6007); its quick stop option 0x605A comes
// from the config.
#include <array>
#include <cstdint>

#include "firmware/drives/object_dictionary.hpp"
#include "firmware/drives/sdo.hpp"

namespace aca::canopen {

inline constexpr int kBootSteps = 25;

struct BootStep {
  SdoRequest request;
  // For uploads: the check on the value read (value & mask) == expect.
  std::uint32_t expect_mask = 0;
  std::uint32_t expect = 0;
  bool identity = false;  // a mismatch is kIdentityMismatch, not kBootFailed
};

using BootPlan = std::array<BootStep, kBootSteps>;

struct BootParameters {
  std::uint16_t heartbeat_ms = 100;          // the drive's producer time, 0x1017
  std::uint32_t following_error_counts = 0;  // 0x6065
  std::uint8_t master_node = 127;            // the heartbeat the drive consumes, 0x1016
  std::uint16_t master_timeout_ms = 250;     // its consumer time
  std::uint16_t quick_stop_option = 6;       // 0x605A
  std::uint32_t vendor_id = 0;               // 0x1018 sub 1, checked
  std::uint32_t product_code = 0;            // 0x1018 sub 2, checked
};

BootPlan make_boot_plan(std::uint8_t node, const BootParameters& p);

}  // namespace aca::canopen
