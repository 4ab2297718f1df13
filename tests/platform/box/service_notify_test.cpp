// `aca run` under systemd's notify protocol (packaging/aca.service, Type=notify): the test plays
// systemd, a datagram socket in NOTIFY_SOCKET and a watchdog period in WATCHDOG_USEC, and reads
// what aca told it: READY once the loop runs, a ping every half period while it cycles, STOPPING
// at the end.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

namespace fs = std::filesystem;

class NotifySocket {
 public:
  explicit NotifySocket(const fs::path& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    fs::remove(path);
    bound_ = fd_ >= 0 && bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifySocket() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) close(fd_);
    fs::remove(path_);
  }
  bool bound() const { return bound_; }
  // Reads as systemd does, while aca runs: a unix datagram queue holds only a few messages, and
  // a sender whose queue is full blocks.
  void start_reading() {
    reader_ = std::thread([this] {
      char buffer[512];
      while (!stop_.load()) {
        const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
        if (n > 0) {
          messages_.emplace_back(buffer, static_cast<std::size_t>(n));
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      }
    });
  }
  std::vector<std::string> stop_reading() {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    return messages_;
  }

 private:
  fs::path path_;
  int fd_ = -1;
  bool bound_ = false;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  std::vector<std::string> messages_;
};

int count_starting(const std::vector<std::string>& messages, const std::string& prefix) {
  int n = 0;
  for (const std::string& m : messages) n += m.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

TEST(ServiceNotify, ReadyThenAWatchdogPingEveryHalfPeriodThenStopping) {
  const fs::path path = fs::temp_directory_path() / ("aca_notify_" + std::to_string(getpid()));
  NotifySocket systemd(path);
  ASSERT_TRUE(systemd.bound()) << path;
  systemd.start_reading();
  const auto started = std::chrono::steady_clock::now();
  const test::CommandOutput r = test::run_with_output(
      "env NOTIFY_SOCKET=" + path.string() + " WATCHDOG_USEC=200000 timeout 30 " +
      test::aca_binary() + " run --config " + test::source_dir() +
      "/config/sim.toml --no-rt --duration 1.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double process_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::vector<std::string> messages = systemd.stop_reading();
  ASSERT_FALSE(messages.empty());
  EXPECT_EQ(messages.front().rfind("READY=1", 0), 0u) << messages.front();
  EXPECT_EQ(messages.back().rfind("STOPPING=1", 0), 0u) << messages.back();
  // One ping per 100 ms while the loop cycles: at least 1.5 s of it (a loaded host may lose a few
  // naps), never more than the process lived (boot and the orderly shutdown come on top).
  const int pings = count_starting(messages, "WATCHDOG=1");
  EXPECT_GE(pings, 8);
  EXPECT_LE(pings, static_cast<int>(process_s / 0.1) + 1) << process_s << " s";
}

// Outside systemd nothing is sent and nothing fails.
TEST(ServiceNotify, WithoutANotifySocketTheRunIsUnchanged) {
  const test::CommandOutput r = test::run_with_output(
      "env -u NOTIFY_SOCKET timeout 30 " + test::aca_binary() + " run --config " +
      test::source_dir() + "/config/sim.toml --no-rt --duration 0.3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace aca
