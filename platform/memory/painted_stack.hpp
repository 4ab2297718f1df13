#pragma once
// Runs a function on a thread whose stack is preallocated at boot, prefaulted and painted with a
// known pattern, then reports how deep the stack was used (paint and scan). The control thread
// of both platforms runs this way, so a stack that grows past its budget is a measured figure,
// not a page fault at run time.
#include <cstddef>
#include <string>

namespace aca::memory {

struct StackReport {
  std::size_t size_bytes = 0;
  std::size_t high_water_bytes = 0;  // deepest use seen
};

class PaintedStack {
 public:
  explicit PaintedStack(std::size_t bytes);  // maps and paints (boot time)
  ~PaintedStack();
  PaintedStack(const PaintedStack&) = delete;
  PaintedStack& operator=(const PaintedStack&) = delete;

  // Runs fn(arg) on a new thread with this stack and waits for it (fn applies any thread
  // settings itself). Returns false with a reason when the thread cannot be started.
  bool run(void (*fn)(void*), void* arg, std::string& error);
  StackReport report() const;

 private:
  void* base_ = nullptr;
  std::size_t bytes_ = 0;
};

}  // namespace aca::memory
