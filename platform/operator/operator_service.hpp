#pragma once
// The operator interface of `aca run`, on its own thread at normal priority: it takes the
// loop's newest status snapshot, serves `aca ctl` (Unix socket) and the status page (HTTP on
// localhost), and prints a one-line status every second when stdout is a terminal. It reads
// only the snapshot and writes only the command mailbox (firmware/control/operator_channel.hpp).
#include <chrono>
#include <string>

#include "firmware/control/config.hpp"
#include "firmware/control/operator_channel.hpp"
#include "platform/operator/ctl_server.hpp"
#include "platform/operator/http_status_server.hpp"
#include "platform/operator/socket_server.hpp"

namespace aca::op {

class OperatorService {
 public:
  explicit OperatorService(OperatorChannel& channel);
  ~OperatorService() { close(); }

  // Opens what the config asks for (socket, status port); false with the reason in error.
  bool open(const OperatorConfig& config, std::string& error);
  // One round: snapshot, servers, terminal line. Never blocks.
  void service();
  // Closes the sockets and removes the socket file; ends the terminal line.
  void close();
  // The servers' poll period: the operator's commands reach the loop within it.
  static constexpr std::chrono::milliseconds kPeriod{10};

 private:
  void print_terminal_line();

  OperatorChannel& channel_;
  HttpStatusHandler http_handler_;
  CtlHandler ctl_handler_;
  SocketServer http_;
  SocketServer ctl_;
  std::string socket_path_;
  bool terminal_ = false;
  bool printed_ = false;
  StatusSnapshot latest_{};
  bool has_latest_ = false;
  std::chrono::steady_clock::time_point next_line_{};
};

}  // namespace aca::op
