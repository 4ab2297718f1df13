// One libFuzzer target per entry: CMake compiles this file once per fuzzer with ACA_FUZZ_ENTRY
// set to the entry's name (tests/fuzz/CMakeLists.txt).
#include "tests/fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return aca::fuzz::ACA_FUZZ_ENTRY(data, size);
}
