// Must link: 32 KiB of real-time state against a 64 KiB budget. The twin of
// rt_budget_exceeded.cpp, so the WILL_FAIL test cannot pass for an unrelated reason.
#include <array>

#include "core/rt_state.hpp"

ACA_RT_STATE std::array<char, 32 * 1024> g_state;

int main() {
  return g_state[0];
}
