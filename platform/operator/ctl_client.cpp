#include "platform/operator/ctl_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace aca::op {
namespace {

// Reads until the server closes, or the deadline.
bool read_all(int fd, std::string& out, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char buffer[4096];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) return n == 0;
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

}  // namespace

CtlReply ctl_request(const std::string& socket_path, const std::string& request, int timeout_ms) {
  CtlReply reply;
  sockaddr_un address{};
  if (socket_path.empty() || socket_path.size() >= sizeof address.sun_path) {
    reply.text = "socket path must be 1 to 107 characters";
    return reply;
  }
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, socket_path.data(), socket_path.size());
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    reply.text = socket_path + ": " + std::strerror(errno) + " (is `aca run` running?)";
    ::close(fd);
    return reply;
  }
  const std::string line = request + "\n";
  const bool sent =
      ::send(fd, line.data(), line.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(line.size());
  const bool answered = sent && read_all(fd, reply.text, timeout_ms);
  ::close(fd);
  if (!answered) {
    reply.text = socket_path + ": no answer from the controller";
    return reply;
  }
  while (!reply.text.empty() && reply.text.back() == '\n') reply.text.pop_back();
  reply.ok = reply.text.rfind("error:", 0) != 0;
  return reply;
}

}  // namespace aca::op
