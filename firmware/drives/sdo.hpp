#pragma once
// CiA 301 SDO, expedited transfers only (every object the master touches is <= 4 bytes):
// request/response encoding and a one-transfer-at-a-time client with a timeout.
#include <cstdint>

#include "core/time.hpp"
#include "firmware/drives/object_dictionary.hpp"
#include "hal/can_port.hpp"

namespace aca::canopen {

struct SdoRequest {
  bool upload = false;  // false: download (write to the drive), true: upload (read)
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 4;  // bytes of a download: 1, 2 or 4
  std::uint32_t value = 0;
};

// Client -> server frames (id 0x600 + node).
hal::CanFrame sdo_request_frame(std::uint8_t node, const SdoRequest& request);
hal::CanFrame sdo_abort_frame(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t abort_code);

// A server response (id 0x580 + node) as the client sees it.
enum class SdoReply : std::uint8_t {
  kMalformed,     // wrong dlc or a command we do not use (segmented, block)
  kDownloadDone,  // 0x60
  kUploadDone,    // 0x4x expedited, value holds the data
  kAbort,         // 0x80, value holds the abort code
};
struct SdoResponse {
  SdoReply reply = SdoReply::kMalformed;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
};
SdoResponse decode_sdo_response(const hal::CanFrame& frame);

// Text of an SDO abort code (CiA 301 table 22).
const char* sdo_abort_text(std::uint32_t abort_code);

// One SDO channel to one server. start() sends nothing itself: the caller sends request_frame()
// so that a refused send (tx queue full) stays the caller's decision.
class SdoClient {
 public:
  enum class Status : std::uint8_t { kIdle, kPending, kDone, kAborted, kTimedOut };

  void start(const SdoRequest& request, TimeNs now);
  // Feeds a response frame from this server; a response that does not match the pending
  // request (index, sub, direction) is ignored and counted.
  void on_response(const hal::CanFrame& frame);
  // Moves a pending transfer past its deadline to kTimedOut.
  void poll(TimeNs now, TimeNs timeout);
  Status status() const { return status_; }
  std::uint32_t value() const { return value_; }  // upload data, or the abort code
  const SdoRequest& request() const { return request_; }
  std::uint32_t mismatched() const { return mismatched_; }
  void reset() { status_ = Status::kIdle; }

 private:
  SdoRequest request_{};
  Status status_ = Status::kIdle;
  TimeNs started_ = 0;
  std::uint32_t value_ = 0;
  std::uint32_t mismatched_ = 0;
};

}  // namespace aca::canopen
