#include "hal/socketcan/can_frame_codec.hpp"

#include <linux/can/error.h>

#include <cerrno>
#include <cstring>

namespace aca::hal::socketcan {

can_frame to_linux(const CanFrame& frame) {
  can_frame out;
  std::memset(&out, 0, sizeof out);
  out.can_id =
      frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.rtr) out.can_id |= CAN_RTR_FLAG;
  out.len = frame.dlc > 8 ? 8 : frame.dlc;
  std::memcpy(out.data, frame.data.data(), 8);
  return out;
}

bool from_linux(const can_frame& in, CanFrame& out) {
  if ((in.can_id & CAN_ERR_FLAG) != 0 || in.len > 8) return false;
  out.extended = (in.can_id & CAN_EFF_FLAG) != 0;
  out.rtr = (in.can_id & CAN_RTR_FLAG) != 0;
  out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.dlc = in.len;
  out.data.fill(0);
  std::memcpy(out.data.data(), in.data, in.len);
  return true;
}

void apply_error_frame(const can_frame& error, CanBusStatus& status) {
  ++status.error_frame_count;
  const canid_t cls = error.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_CRTL) != 0 && error.len >= 2) {
    const std::uint8_t ctrl = error.data[1];
    if ((ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0)
      ++status.rx_overrun_count;
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0 &&
        status.state != BusState::kBusOff)
      status.state = BusState::kErrorPassive;
    if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0 && status.state != BusState::kBusOff)
      status.state = BusState::kErrorActive;
  }
  if ((cls & CAN_ERR_BUSOFF) != 0) status.state = BusState::kBusOff;
  if ((cls & CAN_ERR_RESTARTED) != 0) {
    status.state = BusState::kErrorActive;
    ++status.restart_count;
  }
}

int classify_send_errno(int error_number) {
  // ENOBUFS: the interface's tx queue is full (the SocketCAN case); EAGAIN: the socket's send
  // buffer is (any datagram socket). Both mean "this frame is dropped", never "try again now".
  if (error_number == ENOBUFS || error_number == EAGAIN || error_number == EWOULDBLOCK) return 0;
  return -1;
}

}  // namespace aca::hal::socketcan
