#include "platform/operator/operator_service.hpp"

#include <unistd.h>

#include <cstdio>
#include <vector>

#include "platform/operator/ctl_protocol.hpp"
#include "platform/operator/status_text.hpp"

namespace aca::op {
namespace {

// A client gets this long to send its request and to read the answer.
constexpr std::chrono::milliseconds kClientTimeout{2000};

}  // namespace

OperatorService::OperatorService(OperatorChannel& channel)
    : channel_(channel),
      ctl_handler_(channel, PeerPolicy{}),
      http_(http_handler_, HttpStatusHandler::kMaxRequestBytes, kClientTimeout),
      ctl_(ctl_handler_, kMaxCtlRequestBytes, kClientTimeout) {}

bool OperatorService::open(const OperatorConfig& config, std::string& error) {
  terminal_ = ::isatty(STDOUT_FILENO) == 1;
  printed_ = false;
  has_latest_ = false;
  next_line_ = std::chrono::steady_clock::now();
  next_history_ = next_line_;
  history_.clear();
  if (config.status_port != 0) {
    const int fd = listen_tcp_localhost(config.status_port, error);
    if (fd < 0) return false;
    http_.adopt(fd);
  }
  if (config.socket_path[0] != '\0') {
    PeerPolicy policy;
    const int fd =
        listen_unix(config.socket_path.data(), config.socket_group.data(), policy, error);
    if (fd < 0) {
      close();
      return false;
    }
    ctl_handler_.set_policy(policy);
    ctl_.adopt(fd);
    socket_path_ = config.socket_path.data();
  }
  return true;
}

void OperatorService::service() {
  if (const StatusSnapshot* s = channel_.latest_status()) {
    latest_ = *s;
    has_latest_ = true;
  }
  if (has_latest_ && (http_.is_open() || ctl_.is_open())) {
    const std::string json = status_json(latest_);
    http_handler_.set_status(json);
    ctl_handler_.set_status(json);
    ctl_handler_.set_full_speed_locked(latest_.full_speed_locked);
  }
  if (has_latest_ && http_.is_open()) record_history();
  http_.service();
  ctl_.service();
  print_terminal_line();
}

void OperatorService::record_history() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_history_) return;
  next_history_ = now + kHistoryPeriod;
  history_.push_back(plot_point(latest_));
  if (history_.size() > kHistoryPoints) history_.pop_front();
  const std::vector<PlotPoint> points(history_.begin(), history_.end());
  http_handler_.set_history(history_json(points.data(), points.size()));
}

// Rewrites the same terminal line (carriage return, erase to its end) once a second.
void OperatorService::print_terminal_line() {
  if (!terminal_ || !has_latest_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_line_) return;
  next_line_ = now + std::chrono::seconds(1);
  std::printf("\r\033[K%s", status_line(latest_).c_str());
  std::fflush(stdout);
  printed_ = true;
}

void OperatorService::close() {
  http_.close();
  ctl_.close();
  if (!socket_path_.empty()) ::unlink(socket_path_.c_str());
  socket_path_.clear();
  if (printed_) std::printf("\n");
  printed_ = false;
}

}  // namespace aca::op
