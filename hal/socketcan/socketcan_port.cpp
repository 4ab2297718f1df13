#include "hal/socketcan/socketcan_port.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "hal/socketcan/can_frame_codec.hpp"

namespace aca::hal {

namespace {

// Error frames and undersized datagrams handled per receive() call before giving up: bounded
// so that an error storm cannot hold the control cycle.
constexpr int kMaxSkippedPerCall = 64;

TimeNs clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

bool fail(char* error, std::size_t size, const char* what) {
  std::snprintf(error, size, "%s: %s", what, std::strerror(errno));
  return false;
}

}  // namespace

SocketCanPort::~SocketCanPort() {
  close();
}

void SocketCanPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SocketCanPort::adopt(int fd) {
  close();
  fd_ = fd;
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
}

bool SocketCanPort::open(const char* interface, const std::array<std::uint8_t, kArmJoints>& nodes,
                         char* error, std::size_t error_size) {
  const auto filters = socketcan::master_filters(nodes);
  return bind_filtered(interface, filters.data(), sizeof filters, CAN_ERR_MASK, error, error_size);
}

bool SocketCanPort::open_id(const char* interface, std::uint32_t id, char* error,
                            std::size_t error_size) {
  const can_filter filter{id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  return bind_filtered(interface, &filter, sizeof filter, 0, error, error_size);
}

bool SocketCanPort::bind_filtered(const char* interface, const void* filters,
                                  std::size_t filter_bytes, std::uint32_t error_mask, char* error,
                                  std::size_t error_size) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return fail(error, error_size, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  const can_err_mask_t errors = error_mask;
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", interface);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  const bool ok = setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                             static_cast<socklen_t>(filter_bytes)) == 0 &&
                  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) == 0 &&
                  ioctl(fd, SIOCGIFINDEX, &ifr) == 0;
  if (!ok) {
    fail(error, error_size, interface);
    ::close(fd);
    return false;
  }
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    fail(error, error_size, "bind");
    ::close(fd);
    return false;
  }
  adopt(fd);
  return true;
}

int SocketCanPort::send(const CanFrame& frame) {
  if (fd_ < 0) return -1;
  const can_frame out = socketcan::to_linux(frame);
  const ssize_t n = ::send(fd_, &out, sizeof out, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof out)) return 1;
  const int r = n < 0 ? socketcan::classify_send_errno(errno) : -1;
  if (r == 0) ++status_.tx_queue_full_count;
  return r;
}

int SocketCanPort::receive(CanRxFrame& out) {
  if (fd_ < 0) return -1;
  for (int skipped = 0; skipped < kMaxSkippedPerCall; ++skipped) {
    can_frame in;
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
    if (n != static_cast<ssize_t>(sizeof in) || (msg.msg_flags & MSG_TRUNC) != 0) {
      ++short_datagrams_;
      continue;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      socketcan::apply_error_frame(in, status_);
      continue;
    }
    if (!socketcan::from_linux(in, out.frame)) {
      ++short_datagrams_;
      continue;
    }
    // Kernel timestamp (CLOCK_REALTIME) moved onto the port's clock by the present offset.
    out.rx_time = clock_.now();
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv;
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        const TimeNs kernel = static_cast<TimeNs>(tv.tv_sec) * kNsPerS + tv.tv_usec * kNsPerUs;
        out.rx_time -= clock_ns(CLOCK_REALTIME) - kernel;
        ++kernel_timestamps_;
      }
    }
    return 1;
  }
  return 0;
}

}  // namespace aca::hal
