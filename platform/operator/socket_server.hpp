#pragma once
// A small non-blocking request/response server over any stream socket (the status page's TCP
// socket, `aca ctl`'s Unix socket): one request per connection, then the response, then close.
// It never blocks and never trusts a client: a request longer than the limit, or one that is
// not complete before the deadline (a client that never sends), gets the handler's refusal and
// the connection is closed; a client that never reads its response is dropped at the deadline.
// A fixed table of connections: when it is full, new clients are closed at once.
#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

namespace aca::op {

enum class Refusal { kTooLarge, kTimeout, kNotAllowed };

class RequestHandler {
 public:
  virtual ~RequestHandler() = default;
  // Whether `received` holds a whole request.
  virtual bool complete(std::string_view received) const = 0;
  virtual std::string respond(std::string_view request) = 0;
  virtual std::string refuse(Refusal why) const = 0;
  // Whether the peer of a new connection may talk to this server (Unix socket credentials).
  virtual bool admit(int /*fd*/) const { return true; }
};

class SocketServer {
 public:
  static constexpr int kMaxConnections = 8;
  using Clock = std::chrono::steady_clock;

  SocketServer(RequestHandler& handler, std::size_t max_request_bytes,
               std::chrono::milliseconds timeout)
      : handler_(handler), max_request_bytes_(max_request_bytes), timeout_(timeout) {}
  ~SocketServer() { close(); }
  SocketServer(const SocketServer&) = delete;
  SocketServer& operator=(const SocketServer&) = delete;

  // Takes ownership of a listening socket (made non-blocking here).
  void adopt(int listen_fd);
  bool is_open() const { return listen_fd_ >= 0; }
  // Accepts, reads, responds and writes what it can now; returns at once.
  void service();
  void close();

 private:
  struct Connection {
    int fd = -1;
    std::string in, out;
    std::size_t written = 0;
    bool responding = false;
    bool draining = false;  // response sent: discarding the rest of the request until EOF
    Clock::time_point deadline;
  };
  void accept_new();
  void read_from(Connection& c);
  void write_to(Connection& c);
  static void drain(Connection& c);
  void answer(Connection& c, std::string response);
  static void drop(Connection& c);

  RequestHandler& handler_;
  std::size_t max_request_bytes_;
  std::chrono::milliseconds timeout_;
  int listen_fd_ = -1;
  std::array<Connection, kMaxConnections> connections_{};
};

}  // namespace aca::op
