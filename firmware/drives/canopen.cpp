#include "firmware/drives/canopen.hpp"

namespace aca::canopen {

hal::CanFrame nmt_frame(NmtCommand command, std::uint8_t node) {
  hal::CanFrame f;
  f.id = kNmtId;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

hal::CanFrame sync_frame() {
  hal::CanFrame f;
  f.id = kSyncId;
  f.dlc = 0;
  return f;
}

hal::CanFrame heartbeat_frame(std::uint8_t node, NmtState state) {
  hal::CanFrame f;
  f.id = kHeartbeatBase + node;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

CobId classify(const hal::CanFrame& frame) {
  if (frame.extended || frame.id > 0x7FF) return {};
  const std::uint32_t base = frame.id & 0x780;
  const auto node = static_cast<std::uint8_t>(frame.id & 0x7F);
  if (frame.id == kNmtId) return {Function::kNmt, 0};
  if (frame.id == kSyncId) return {Function::kSync, 0};
  if (node == 0) return {};
  switch (base) {
    case kEmcyBase:
      return {Function::kEmcy, node};
    case kTpdo1Base:
      return {Function::kTpdo1, node};
    case kRpdo1Base:
      return {Function::kRpdo1, node};
    case kSdoTxBase:
      return {Function::kSdoTx, node};
    case kSdoRxBase:
      return {Function::kSdoRx, node};
    case kHeartbeatBase:
      return {Function::kHeartbeat, node};
    default:
      return {};
  }
}

bool decode_emcy(const hal::CanFrame& frame, Emcy& out) {
  if (frame.dlc != 8 || frame.rtr) return false;
  out.error_code = static_cast<std::uint16_t>(get_le(frame, 0, 2));
  out.error_register = frame.data[2];
  for (int i = 0; i < 5; ++i) out.manufacturer[i] = frame.data[static_cast<std::size_t>(3 + i)];
  return true;
}

hal::CanFrame emcy_frame(std::uint8_t node, std::uint16_t error_code, std::uint8_t error_register) {
  hal::CanFrame f;
  f.id = kEmcyBase + node;
  f.dlc = 8;
  put_le(f, 0, 2, error_code);
  f.data[2] = error_register;
  return f;
}

namespace {

struct CodeText {
  std::uint16_t code;
  const char* text;
};

// Exact codes (CiA 301 table 21, CiA 402 annex) before the class fall-back.
constexpr CodeText kExact[] = {
    {0x0000, "error reset or no error"},
    {0x1000, "generic error"},
    {0x2310, "continuous over-current"},
    {0x2320, "short circuit"},
    {0x3210, "DC link over-voltage"},
    {0x3220, "DC link under-voltage"},
    {0x4210, "excess temperature device"},
    {0x5530, "EEPROM error"},
    {0x7305, "incremental sensor 1 fault"},
    {0x8110, "CAN overrun (objects lost)"},
    {0x8120, "CAN in error passive mode"},
    {0x8130, "life guard error or heartbeat error"},
    {0x8140, "recovered from bus off"},
    {0x8611, "following error"},
    {0x8612, "reference limit"},
    {0xFF00, "device specific"},
};

constexpr CodeText kClasses[] = {
    {0x1000, "generic error"},        {0x2000, "current"},         {0x3000, "voltage"},
    {0x4000, "temperature"},          {0x5000, "device hardware"}, {0x6000, "device software"},
    {0x7000, "additional modules"},   {0x8000, "monitoring"},      {0x9000, "external error"},
    {0xF000, "additional functions"},
};

}  // namespace

const char* emcy_text(std::uint16_t error_code) {
  for (const CodeText& c : kExact) {
    if (c.code == error_code) return c.text;
  }
  if ((error_code & 0xFF00) == 0xFF00) return "device specific";
  for (const CodeText& c : kClasses) {
    if ((error_code & 0xF000) == c.code) return c.text;
  }
  return "unknown error code";
}

}  // namespace aca::canopen
