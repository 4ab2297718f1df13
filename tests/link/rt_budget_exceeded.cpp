// Must NOT link: 128 KiB of real-time state against the 64 KiB budget this target is linked with
// (CMakeLists.txt, test link_budget_exceeded, WILL_FAIL).
#include <array>

#include "core/rt_state.hpp"

ACA_RT_STATE std::array<char, 128 * 1024> g_oversized_state;

int main() {
  return g_oversized_state[0];
}
