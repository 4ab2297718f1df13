#include "firmware/drives/sdo.hpp"

#include "firmware/drives/canopen.hpp"

namespace aca::canopen {

namespace {

// Command specifiers (CiA 301 7.2.4.3): ccs/scs in bits 7..5.
constexpr std::uint8_t kInitiateDownload = 0x20;  // ccs 1
constexpr std::uint8_t kInitiateUpload = 0x40;    // ccs 2
constexpr std::uint8_t kDownloadResponse = 0x60;  // scs 3
constexpr std::uint8_t kUploadResponse = 0x40;    // scs 2
constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t kExpedited = 0x02;      // e
constexpr std::uint8_t kSizeIndicated = 0x01;  // s

void put_multiplexer(hal::CanFrame& f, std::uint16_t index, std::uint8_t sub) {
  put_le(f, 1, 2, index);
  f.data[3] = sub;
}

}  // namespace

hal::CanFrame sdo_request_frame(std::uint8_t node, const SdoRequest& request) {
  hal::CanFrame f;
  f.id = kSdoRxBase + node;
  f.dlc = 8;
  if (request.upload) {
    f.data[0] = kInitiateUpload;
  } else {
    const int unused = 4 - request.size;  // n: bytes of data[4..7] that carry no data
    f.data[0] =
        static_cast<std::uint8_t>(kInitiateDownload | (unused << 2) | kExpedited | kSizeIndicated);
    put_le(f, 4, request.size, request.value);
  }
  put_multiplexer(f, request.index, request.sub);
  return f;
}

hal::CanFrame sdo_abort_frame(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t abort_code) {
  hal::CanFrame f;
  f.id = cob_id;
  f.dlc = 8;
  f.data[0] = kAbort;
  put_multiplexer(f, index, sub);
  put_le(f, 4, 4, abort_code);
  return f;
}

SdoResponse decode_sdo_response(const hal::CanFrame& frame) {
  SdoResponse r;
  if (frame.dlc != 8 || frame.rtr) return r;
  r.index = static_cast<std::uint16_t>(get_le(frame, 1, 2));
  r.sub = frame.data[3];
  const std::uint8_t cmd = frame.data[0];
  if (cmd == kAbort) {
    r.reply = SdoReply::kAbort;
    r.value = get_le(frame, 4, 4);
  } else if (cmd == kDownloadResponse) {
    r.reply = SdoReply::kDownloadDone;
  } else if ((cmd & 0xE0) == kUploadResponse && (cmd & kExpedited) != 0) {
    // Size indicated: n = bytes without data; otherwise all four bytes are taken.
    const int size = (cmd & kSizeIndicated) != 0 ? 4 - ((cmd >> 2) & 0x3) : 4;
    r.reply = SdoReply::kUploadDone;
    r.value = get_le(frame, 4, size);
  }
  return r;
}

namespace {

struct AbortText {
  std::uint32_t code;
  const char* text;
};

constexpr AbortText kAbortTexts[] = {
    {0x05030000, "toggle bit not alternated"},
    {0x05040000, "SDO protocol timed out"},
    {0x05040001, "client/server command specifier not valid or unknown"},
    {0x05040002, "invalid block size"},
    {0x05040003, "invalid sequence number"},
    {0x05040004, "CRC error"},
    {0x05040005, "out of memory"},
    {0x06010000, "unsupported access to an object"},
    {0x06010001, "attempt to read a write only object"},
    {0x06010002, "attempt to write a read only object"},
    {0x06020000, "object does not exist in the object dictionary"},
    {0x06040041, "object cannot be mapped to the PDO"},
    {0x06040042, "number and length of objects to be mapped would exceed PDO length"},
    {0x06040043, "general parameter incompatibility"},
    {0x06040047, "general internal incompatibility in the device"},
    {0x06060000, "access failed due to a hardware error"},
    {0x06070010, "data type does not match, length of service parameter does not match"},
    {0x06070012, "data type does not match, length of service parameter too high"},
    {0x06070013, "data type does not match, length of service parameter too low"},
    {0x06090011, "sub-index does not exist"},
    {0x06090030, "invalid value for parameter"},
    {0x06090031, "value of parameter written too high"},
    {0x06090032, "value of parameter written too low"},
    {0x06090036, "maximum value is less than minimum value"},
    {0x060A0023, "resource not available: SDO connection"},
    {0x08000000, "general error"},
    {0x08000020, "data cannot be transferred or stored to the application"},
    {0x08000021, "data cannot be transferred or stored because of local control"},
    {0x08000022, "data cannot be transferred or stored because of the present device state"},
    {0x08000023, "object dictionary dynamic generation fails or no object dictionary present"},
    {0x08000024, "no data available"},
};

}  // namespace

const char* sdo_abort_text(std::uint32_t abort_code) {
  for (const AbortText& a : kAbortTexts) {
    if (a.code == abort_code) return a.text;
  }
  return "unknown abort code";
}

void SdoClient::start(const SdoRequest& request, TimeNs now) {
  request_ = request;
  status_ = Status::kPending;
  started_ = now;
  value_ = 0;
}

void SdoClient::on_response(const hal::CanFrame& frame) {
  const SdoResponse r = decode_sdo_response(frame);
  const bool matches =
      status_ == Status::kPending && r.index == request_.index && r.sub == request_.sub &&
      (r.reply == SdoReply::kAbort ||
       r.reply == (request_.upload ? SdoReply::kUploadDone : SdoReply::kDownloadDone));
  if (!matches) {
    ++mismatched_;
    return;
  }
  value_ = r.value;
  status_ = r.reply == SdoReply::kAbort ? Status::kAborted : Status::kDone;
}

void SdoClient::poll(TimeNs now, TimeNs timeout) {
  if (status_ == Status::kPending && now - started_ >= timeout) status_ = Status::kTimedOut;
}

}  // namespace aca::canopen
