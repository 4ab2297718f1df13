#pragma once
// The operator interface of `aca run`, on its own thread at normal priority: it takes the
// loop's newest status snapshot, serves `aca ctl` (Unix socket) and the status page (HTTP on
// localhost), and prints a one-line status every second when stdout is a terminal. It reads
// only the snapshot and writes only the command mailbox (firmware/control/operator_channel.hpp).
#include <chrono>
#include <deque>
#include <string>

#include "firmware/control/config.hpp"
#include "firmware/control/operator_channel.hpp"
#include "platform/operator/ctl_server.hpp"
#include "platform/operator/http_status_server.hpp"
#include "platform/operator/socket_server.hpp"
#include "platform/operator/status_text.hpp"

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
  void record_history();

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
  // The plot's last minute at the page's poll rate, oldest first.
  static constexpr std::size_t kHistoryPoints = 300;
  static constexpr std::chrono::milliseconds kHistoryPeriod{200};
  std::deque<PlotPoint> history_;
  std::chrono::steady_clock::time_point next_history_{};
};

}  // namespace aca::op
