#pragma once
// A child process the test runs alongside itself (`aca run` serving its operator interface):
// started through /bin/sh with its output to a file, ended by SIGTERM (then SIGKILL) when the
// object goes, so a failing test never leaves it behind.
#include <sys/types.h>

#include <string>

namespace aca::test {

class ChildProcess {
 public:
  explicit ChildProcess(const std::string& command_line);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  // Waits up to timeout_s for the exit; its status, or -1 when it did not exit normally in time.
  int wait(double timeout_s);
  // Everything it printed so far.
  std::string output() const;

 private:
  pid_t pid_ = -1;
  std::string output_path_;
};

}  // namespace aca::test
