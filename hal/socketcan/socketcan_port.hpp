#pragma once
// hal::CanPort over a SocketCAN raw socket (CAN_RAW): receive filters for exactly the master's
// ids, error frames decoded into the bus state, non-blocking send where a full tx queue
// (ENOBUFS) is counted and the frame dropped, kernel receive timestamps (SO_TIMESTAMP).
//
// open() binds a PF_CAN socket to an interface; adopt() takes any datagram fd carrying struct
// can_frame (a socketpair in the tests: this kernel has no AF_CAN), so framing, error frames,
// timestamps and the tx-full path run the same code either way.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/arm.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"

namespace aca::hal {

class SocketCanPort final : public CanPort {
 public:
  // clock: the clock rx_time is expressed on (the loop's CLOCK_MONOTONIC clock).
  explicit SocketCanPort(const Clock& clock) : clock_(clock) {}
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  // Opens and binds interface; on failure returns false with the reason in error.
  bool open(const char* interface, const std::array<std::uint8_t, kArmJoints>& nodes, char* error,
            std::size_t error_size);
  // Opens interface for one standard id only (a safety relay's status message), no error frames.
  bool open_id(const char* interface, std::uint32_t id, char* error, std::size_t error_size);
  // Takes ownership of a datagram fd (made non-blocking, timestamps requested).
  void adopt(int fd);
  void close();

  int send(const CanFrame& frame) override;
  int receive(CanRxFrame& out) override;
  CanBusStatus status() const override { return status_; }

  int fd() const { return fd_; }
  std::uint32_t short_datagrams() const { return short_datagrams_; }  // not a can_frame: dropped
  std::uint32_t kernel_timestamps() const { return kernel_timestamps_; }  // rx with SO_TIMESTAMP

 private:
  bool bind_filtered(const char* interface, const void* filters, std::size_t filter_bytes,
                     std::uint32_t error_mask, char* error, std::size_t error_size);

  const Clock& clock_;
  int fd_ = -1;
  CanBusStatus status_{};
  std::uint32_t short_datagrams_ = 0;
  std::uint32_t kernel_timestamps_ = 0;
};

}  // namespace aca::hal
