#pragma once
// The status page's HTTP/1.1 server on 127.0.0.1 (operator.status_port): GET / (the page),
// GET /status.json (the newest snapshot) and GET /history.json (the plot's last minute), one
// request per connection. Our own ~100 lines over
// POSIX sockets rather than a library: two read-only resources need no more, and the request
// limits (size, time) are ours to state and test.
#include <cstdint>
#include <string>
#include <string_view>

#include "platform/operator/socket_server.hpp"

namespace aca::op {

class HttpStatusHandler : public RequestHandler {
 public:
  static constexpr std::size_t kMaxRequestBytes = 8192;

  // The JSON of the newest snapshot (the operator thread keeps it current).
  void set_status(std::string json) { status_json_ = std::move(json); }
  // The plot's last minute (GET /history.json), so a page opened late starts with it.
  void set_history(std::string json) { history_json_ = std::move(json); }

  bool complete(std::string_view received) const override;
  std::string respond(std::string_view request) override;
  std::string refuse(Refusal why) const override;

 private:
  std::string status_json_ = "{}";
  std::string history_json_ = "[]";
};

// The response to one whole request (exposed for the tests).
std::string http_response(int code, std::string_view content_type, std::string_view body);

// A listening TCP socket on 127.0.0.1:port, or -1 with the reason in error.
int listen_tcp_localhost(std::uint16_t port, std::string& error);

}  // namespace aca::op
