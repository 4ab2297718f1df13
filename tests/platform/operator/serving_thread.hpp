#pragma once
// Runs a server's service() every millisecond on a thread of its own for the test's lifetime.
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

namespace aca::test {

class ServingThread {
 public:
  explicit ServingThread(std::function<void()> service)
      : thread_([this, service = std::move(service)] {
          while (!stop_.load()) {
            service();
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
        }) {}
  ~ServingThread() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace aca::test
