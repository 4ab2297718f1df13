#include "platform/operator/socket_server.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace aca::op {
namespace {

void set_non_blocking(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

}  // namespace

void SocketServer::adopt(int listen_fd) {
  close();
  listen_fd_ = listen_fd;
  set_non_blocking(listen_fd_);
}

void SocketServer::close() {
  for (Connection& c : connections_) drop(c);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

void SocketServer::drop(Connection& c) {
  if (c.fd >= 0) ::close(c.fd);
  c = Connection{};
}

void SocketServer::service() {
  if (listen_fd_ < 0) return;
  accept_new();
  const Clock::time_point now = Clock::now();
  for (Connection& c : connections_) {
    if (c.fd < 0) continue;
    if (c.draining) {
      if (now >= c.deadline)
        drop(c);
      else
        drain(c);
      continue;
    }
    if (!c.responding) read_from(c);
    if (c.fd >= 0 && !c.responding && now >= c.deadline) {
      // It had its time: the refusal gets one more deadline to be read.
      answer(c, handler_.refuse(Refusal::kTimeout));
    } else if (c.fd >= 0 && c.responding && now >= c.deadline) {
      drop(c);  // never read its response
    }
    if (c.fd >= 0 && c.responding) write_to(c);
  }
}

void SocketServer::accept_new() {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: nobody waiting (or a transient error: next time)
    Connection* slot = nullptr;
    for (Connection& c : connections_) {
      if (c.fd < 0) {
        slot = &c;
        break;
      }
    }
    if (slot == nullptr) {
      ::close(fd);  // full: the client sees the connection closed and may retry
      continue;
    }
    slot->fd = fd;
    slot->deadline = Clock::now() + timeout_;
    if (!handler_.admit(fd)) answer(*slot, handler_.refuse(Refusal::kNotAllowed));
  }
}

void SocketServer::read_from(Connection& c) {
  char buffer[1024];
  while (true) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
    if (n == 0) {
      drop(c);  // the client gave up before its request was complete
      return;
    }
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop(c);
      return;
    }
    c.in.append(buffer, static_cast<std::size_t>(n));
    if (c.in.size() > max_request_bytes_) {
      answer(c, handler_.refuse(Refusal::kTooLarge));
      return;
    }
    if (handler_.complete(c.in)) {
      answer(c, handler_.respond(c.in));
      return;
    }
  }
}

void SocketServer::answer(Connection& c, std::string response) {
  c.out = std::move(response);
  c.written = 0;
  c.responding = true;
  c.in.clear();
  c.deadline = Clock::now() + timeout_;
}

void SocketServer::write_to(Connection& c) {
  while (c.written < c.out.size()) {
    const ssize_t n =
        ::send(c.fd, c.out.data() + c.written, c.out.size() - c.written, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop(c);
      return;
    }
    c.written += static_cast<std::size_t>(n);
  }
  // All out: close our side, and read what the client still sends until it closes, so that
  // closing with unread bytes does not reset the connection before the client read the answer.
  ::shutdown(c.fd, SHUT_WR);
  c.draining = true;
  drain(c);
}

void SocketServer::drain(Connection& c) {
  char buffer[1024];
  while (true) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
    if (n > 0) continue;
    if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) drop(c);
    return;
  }
}

}  // namespace aca::op
