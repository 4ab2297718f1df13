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
constexpr std::uint8_t kExpedited = 0x02;             // e
constexpr std::uint8_t kSizeIndicated = 0x01;         // s
constexpr std::uint8_t kUploadSegmentRequest = 0x60;  // ccs 3, toggle in bit 4
constexpr std::uint8_t kToggle = 0x10;                // t
constexpr std::uint8_t kLastSegment = 0x01;           // c
constexpr int kSegmentBytes = 7;                      // data bytes of one segment
constexpr std::uint32_t kSdoAbortOutOfMemory = 0x05040005;
constexpr std::uint32_t kSdoAbortTooHigh = 0x06070012;  // more data than the object holds
constexpr std::uint32_t kSdoAbortTooLow = 0x06070013;   // less data than announced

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
  } else if (request.data != nullptr) {
    // Segmented: the size in data[4..7], the bytes in the segments that follow.
    f.data[0] = kInitiateDownload | kSizeIndicated;
    put_le(f, 4, 4, request.length);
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
  const std::uint8_t cmd = frame.data[0];
  const int scs = cmd >> 5;
  if (scs == 0 || scs == 1) {  // segments carry no multiplexer
    r.reply = scs == 0 ? SdoReply::kUploadSegment : SdoReply::kDownloadSegment;
    r.toggle = (cmd & kToggle) != 0;
    r.last = (cmd & kLastSegment) != 0;
    r.segment_bytes = static_cast<std::uint8_t>(kSegmentBytes - ((cmd >> 1) & 0x7));
    return r;
  }
  r.index = static_cast<std::uint16_t>(get_le(frame, 1, 2));
  r.sub = frame.data[3];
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
    r.segment_bytes = static_cast<std::uint8_t>(size);
  } else if ((cmd & 0xE0) == kUploadResponse && (cmd & 0x0C) == 0) {
    // Segmented upload: the size when indicated (0: not said).
    r.reply = SdoReply::kUploadSegmented;
    r.value = (cmd & kSizeIndicated) != 0 ? get_le(frame, 4, 4) : 0;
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

void SdoClient::start(std::uint8_t node, const SdoRequest& request, TimeNs now) {
  request_ = request;
  node_ = node;
  status_ = Status::kPending;
  segmented_ = false;
  toggle_ = false;
  started_ = now;
  value_ = 0;
  length_ = 0;
  expected_ = 0;
  has_frame_ = false;
  // A download longer than the buffer, or segmented without bytes, is the caller's bug: refused
  // before anything goes out.
  if (!request.upload && request.data != nullptr && request.length > kSdoMaxData) {
    status_ = Status::kAborted;
    value_ = kSdoAbortTooHigh;
  }
}

void SdoClient::on_response(const hal::CanFrame& frame) {
  const SdoResponse r = decode_sdo_response(frame);
  if (status_ != Status::kPending) {
    ++mismatched_;
    return;
  }
  if (r.reply == SdoReply::kAbort &&
      (segmented_ || (r.index == request_.index && r.sub == request_.sub))) {
    status_ = Status::kAborted;  // the server gave up: nothing to answer
    value_ = r.value;
    has_frame_ = false;
    return;
  }
  if (segmented_) return on_segment(r, frame);
  on_initiate(r);
}

// The server's answer to the initiate request: done (expedited), or the segments begin.
void SdoClient::on_initiate(const SdoResponse& r) {
  const bool same_object = r.index == request_.index && r.sub == request_.sub;
  if (!same_object) {
    ++mismatched_;
    return;
  }
  if (request_.upload && r.reply == SdoReply::kUploadDone) {
    length_ = r.segment_bytes;
    for (int i = 0; i < length_; ++i)
      data_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(r.value >> (8 * i));
    return done_with(r.value);
  }
  if (request_.upload && r.reply == SdoReply::kUploadSegmented) {
    if (r.value > static_cast<std::uint32_t>(kSdoMaxData)) return abort(kSdoAbortOutOfMemory);
    expected_ = r.value == 0 ? -1 : static_cast<int>(r.value);
    segmented_ = true;
    return queue_upload_request();
  }
  if (!request_.upload && r.reply == SdoReply::kDownloadDone) {
    if (request_.data == nullptr) return done_with(0);
    segmented_ = true;
    return queue_download_segment();
  }
  ++mismatched_;  // another direction's answer: not ours
}

// One segment answered: its toggle must be the one asked for, its data must fit.
void SdoClient::on_segment(const SdoResponse& r, const hal::CanFrame& frame) {
  const SdoReply want = request_.upload ? SdoReply::kUploadSegment : SdoReply::kDownloadSegment;
  if (r.reply != want) return abort(kSdoAbortBadCommand);
  if (r.toggle != toggle_) return abort(kSdoAbortToggle);
  toggle_ = !toggle_;
  if (!request_.upload) {
    if (length_ >= request_.length) return done_with(0);
    return queue_download_segment();
  }
  const int room = expected_ >= 0 ? expected_ : kSdoMaxData;
  if (length_ + r.segment_bytes > room)
    return abort(expected_ >= 0 ? kSdoAbortTooHigh : kSdoAbortOutOfMemory);
  for (int i = 0; i < r.segment_bytes; ++i)
    data_[static_cast<std::size_t>(length_ + i)] = frame.data[static_cast<std::size_t>(1 + i)];
  length_ += r.segment_bytes;
  if (!r.last) return queue_upload_request();
  if (expected_ >= 0 && length_ != expected_) return abort(kSdoAbortTooLow);
  std::uint32_t first = 0;
  for (int i = length_ < 4 ? length_ - 1 : 3; i >= 0; --i)
    first = first << 8 | data_[static_cast<std::size_t>(i)];
  done_with(first);
}

void SdoClient::queue_upload_request() {
  frame_ = hal::CanFrame{};
  frame_.id = kSdoRxBase + node_;
  frame_.dlc = 8;
  frame_.data[0] = static_cast<std::uint8_t>(kUploadSegmentRequest | (toggle_ ? kToggle : 0));
  has_frame_ = true;
}

void SdoClient::queue_download_segment() {
  const int bytes =
      request_.length - length_ < kSegmentBytes ? request_.length - length_ : kSegmentBytes;
  const bool last = length_ + bytes >= request_.length;
  frame_ = hal::CanFrame{};
  frame_.id = kSdoRxBase + node_;
  frame_.dlc = 8;
  frame_.data[0] = static_cast<std::uint8_t>(
      (toggle_ ? kToggle : 0) | (kSegmentBytes - bytes) << 1 | (last ? kLastSegment : 0));
  for (int i = 0; i < bytes; ++i)
    frame_.data[static_cast<std::size_t>(1 + i)] = request_.data[length_ + i];
  length_ += bytes;
  has_frame_ = true;
}

// CiA 301: the client that ends a transfer for a protocol error tells the server.
void SdoClient::abort(std::uint32_t code) {
  status_ = Status::kAborted;
  value_ = code;
  frame_ = sdo_abort_frame(kSdoRxBase + node_, request_.index, request_.sub, code);
  has_frame_ = true;
}

void SdoClient::done_with(std::uint32_t value) {
  status_ = Status::kDone;
  value_ = value;
  has_frame_ = false;
}

bool SdoClient::next_frame(TimeNs now, hal::CanFrame& out) {
  if (!has_frame_) return false;
  out = frame_;
  has_frame_ = false;
  started_ = now;
  return true;
}

void SdoClient::poll(TimeNs now, TimeNs timeout) {
  if (status_ == Status::kPending && now - started_ >= timeout) status_ = Status::kTimedOut;
}

}  // namespace aca::canopen
