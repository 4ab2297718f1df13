#pragma once
// CiA 301 SDO: expedited transfers (objects of up to 4 bytes) and segmented ones (longer
// objects, up to kSdoMaxData bytes: a device name), request/response encoding and a
// one-transfer-at-a-time client with a timeout. A segmented transfer is a conversation: the
// client hands the caller each frame it wants sent (next_frame()); a server frame out of turn
// (a toggle bit not alternated, more data than announced, a command that does not belong)
// aborts the transfer and tells the server so.
#include <array>
#include <cstdint>

#include "core/time.hpp"
#include "firmware/drives/object_dictionary.hpp"
#include "hal/can_port.hpp"

namespace aca::canopen {

inline constexpr int kSdoMaxData = 64;  // longest object a transfer carries (bytes)

struct SdoRequest {
  bool upload = false;  // false: download (write to the drive), true: upload (read)
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 4;  // bytes of an expedited download: 1, 2 or 4
  std::uint32_t value = 0;
  // A segmented download (length > 4, at most kSdoMaxData): the bytes, kept alive by the caller
  // until the transfer ends. nullptr: an expedited download of value.
  const std::uint8_t* data = nullptr;
  std::uint16_t length = 0;
};

// Client -> server frames (id 0x600 + node).
hal::CanFrame sdo_request_frame(std::uint8_t node, const SdoRequest& request);
hal::CanFrame sdo_abort_frame(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t abort_code);

// A server response (id 0x580 + node) as the client sees it.
enum class SdoReply : std::uint8_t {
  kMalformed,        // wrong dlc or a command we do not use (block transfers)
  kDownloadDone,     // 0x60: initiate download response
  kUploadDone,       // 0x4x expedited, value holds the data
  kUploadSegmented,  // 0x41/0x40 not expedited: a segmented upload follows, value = its size
  kUploadSegment,    // scs 0: up to 7 bytes of data in data[1..], toggle, last
  kDownloadSegment,  // scs 1: a download segment acknowledged, toggle
  kAbort,            // 0x80, value holds the abort code
};
struct SdoResponse {
  SdoReply reply = SdoReply::kMalformed;
  std::uint16_t index = 0;  // initiate responses and aborts only
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
  bool toggle = false;             // segments
  bool last = false;               // upload segment: c, no more segments
  std::uint8_t segment_bytes = 0;  // upload segment: bytes of data[1..7]
};
SdoResponse decode_sdo_response(const hal::CanFrame& frame);

// Text of an SDO abort code (CiA 301 table 22).
const char* sdo_abort_text(std::uint32_t abort_code);

// One SDO channel to one server. start() sends nothing itself: the caller sends request_frame()
// so that a refused send (tx queue full) stays the caller's decision.
class SdoClient {
 public:
  enum class Status : std::uint8_t { kIdle, kPending, kDone, kAborted, kTimedOut };

  // node: the server's, for the frames the client sends in a segmented transfer.
  void start(std::uint8_t node, const SdoRequest& request, TimeNs now);
  // Feeds a response frame from this server; a response that does not match the pending
  // request (index, sub, direction) is ignored and counted; one that breaks a segmented
  // transfer aborts it (status kAborted, value() the abort code, an abort frame to send).
  void on_response(const hal::CanFrame& frame);
  // The next frame of a segmented transfer (a segment, a segment request, an abort) for the
  // caller to send; false when there is none. The timeout restarts with each frame taken.
  bool next_frame(TimeNs now, hal::CanFrame& out);
  // Moves a pending transfer past its deadline to kTimedOut.
  void poll(TimeNs now, TimeNs timeout);
  Status status() const { return status_; }
  std::uint32_t value() const { return value_; }  // upload data (first 4 bytes), or abort code
  // An upload's bytes (expedited or segmented) and their count.
  const std::uint8_t* data() const { return data_.data(); }
  int length() const { return length_; }
  const SdoRequest& request() const { return request_; }
  std::uint32_t mismatched() const { return mismatched_; }
  void reset() {
    status_ = Status::kIdle;
    has_frame_ = false;
  }

 private:
  void on_initiate(const SdoResponse& r);
  void on_segment(const SdoResponse& r, const hal::CanFrame& frame);
  void queue_upload_request();
  void queue_download_segment();
  void abort(std::uint32_t code);
  void done_with(std::uint32_t value);

  SdoRequest request_{};
  std::uint8_t node_ = 0;
  Status status_ = Status::kIdle;
  bool segmented_ = false;  // past the initiate exchange of a segmented transfer
  bool toggle_ = false;     // of the next segment
  TimeNs started_ = 0;
  std::uint32_t value_ = 0;
  std::uint32_t mismatched_ = 0;
  std::array<std::uint8_t, kSdoMaxData> data_{};
  int length_ = 0;    // bytes received (upload) or sent (download)
  int expected_ = 0;  // bytes the server announced (segmented upload)
  hal::CanFrame frame_{};
  bool has_frame_ = false;
};

}  // namespace aca::canopen
