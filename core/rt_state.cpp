#include "core/rt_state.hpp"

// Defined by linker/rt_state.ld; weak so that a binary linked without the script still links
// (and reports zero).
extern "C" {
extern char __aca_rt_state_start[] __attribute__((weak));
extern char __aca_rt_state_end[] __attribute__((weak));
}

namespace aca {

std::size_t rt_state_bytes() {
  if (__aca_rt_state_start == nullptr || __aca_rt_state_end == nullptr) return 0;
  return static_cast<std::size_t>(__aca_rt_state_end - __aca_rt_state_start);
}

void prefault_rt_state() {
  constexpr std::size_t kPage = 4096;
  volatile char* bytes = __aca_rt_state_start;
  const std::size_t n = rt_state_bytes();
  for (std::size_t i = 0; i < n; i += kPage) bytes[i] = bytes[i];
}

}  // namespace aca
