#include "firmware/drives/boot_plan.hpp"

#include "firmware/drives/canopen.hpp"
#include "firmware/drives/cia402.hpp"
#include "firmware/drives/drive_config.hpp"

namespace aca::canopen {

namespace {

BootStep write(std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value) {
  BootStep s;
  s.request = {false, index, sub, size, value};
  return s;
}

BootStep check(std::uint16_t index, std::uint8_t sub, std::uint32_t mask, std::uint32_t expect) {
  BootStep s;
  s.request = {true, index, sub, 4, 0};
  s.expect_mask = mask;
  s.expect = expect;
  return s;
}

BootStep check_identity(std::uint8_t sub, std::uint32_t expect) {
  BootStep s = check(kIdentity, sub, 0xFFFFFFFFu, expect);
  s.identity = true;
  return s;
}

}  // namespace

BootPlan make_boot_plan(std::uint8_t node, const BootParameters& p) {
  using namespace cia402;
  const std::uint32_t rpdo_id = kRpdo1Base + node;
  const std::uint32_t tpdo_id = kTpdo1Base + node;
  return {{
      check(kDeviceType, 0, 0xFFFF, kDeviceProfile),
      check_identity(1, p.vendor_id),
      check_identity(2, p.product_code),
      check(kDeviceName, 0, 0, 0),
      write(kRpdo1Comm, 1, 4, kPdoCobIdInvalid | rpdo_id),
      write(kRpdo1Map, 0, 1, 0),
      write(kRpdo1Map, 1, 4, pdo_map_entry(kControlword, 0, 16)),
      write(kRpdo1Map, 2, 4, pdo_map_entry(kTargetPosition, 0, 32)),
      write(kRpdo1Map, 0, 1, 2),
      write(kRpdo1Comm, 2, 1, kTransmissionSyncEvery1),
      write(kRpdo1Comm, 1, 4, rpdo_id),
      write(kTpdo1Comm, 1, 4, kPdoCobIdInvalid | tpdo_id),
      write(kTpdo1Map, 0, 1, 0),
      write(kTpdo1Map, 1, 4, pdo_map_entry(kStatusword, 0, 16)),
      write(kTpdo1Map, 2, 4, pdo_map_entry(kPositionActual, 0, 32)),
      write(kTpdo1Map, 0, 1, 2),
      write(kTpdo1Comm, 2, 1, kTransmissionSyncEvery1),
      write(kTpdo1Comm, 1, 4, tpdo_id),
      write(kModesOfOperation, 0, 1, static_cast<std::uint8_t>(kModeCsp)),
      check(kModesOfOperationDisplay, 0, 0xFF, static_cast<std::uint8_t>(kModeCsp)),
      write(kFollowingErrorWindow, 0, 4, p.following_error_counts),
      write(kQuickStopOption, 0, 2, p.quick_stop_option),
      write(kAbortConnectionOption, 0, 2, kAbortConnectionQuickStop),
      write(kHeartbeatConsumer, 1, 4,
            static_cast<std::uint32_t>(p.master_node) << 16 | p.master_timeout_ms),
      write(kHeartbeatProducer, 0, 2, p.heartbeat_ms),
  }};
}

}  // namespace aca::canopen
