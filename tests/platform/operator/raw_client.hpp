#pragma once
// The operator tests' own clients: raw bytes to a TCP port on 127.0.0.1 or to a Unix socket,
// and what comes back until the server closes (bounded in time, so a hang fails the test).
#include <cstdint>
#include <string>

namespace aca::test {

struct RawReply {
  bool connected = false;
  bool closed = false;  // the server closed the connection (false: timed out)
  std::string text;
};

// Sends request (may be empty: a client that never sends) and reads for up to timeout_ms.
RawReply tcp_exchange(std::uint16_t port, const std::string& request, int timeout_ms = 3000);
RawReply unix_exchange(const std::string& path, const std::string& request, int timeout_ms = 3000);
// GET target over HTTP/1.1; the whole response (headers and body).
RawReply http_get(std::uint16_t port, const std::string& target);
// The body of an HTTP response ("" when there is none).
std::string http_body(const std::string& response);
// A TCP port that was free a moment ago.
std::uint16_t free_tcp_port();

}  // namespace aca::test
