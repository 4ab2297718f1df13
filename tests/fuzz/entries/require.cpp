#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_entries.hpp"

namespace aca::fuzz {

void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz property violated: %s\n", property);
  std::abort();
}

}  // namespace aca::fuzz
