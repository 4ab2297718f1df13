#pragma once
// Heap-allocation counter: the real guard behind "no heap once the loop runs".
//
// alloc_counter.cpp interposes malloc/calloc/realloc/free/aligned allocation and every form of
// operator new/delete for the whole executable. Counting is per thread: the control thread arms
// it after boot, so allocations by other threads (the logger, libfreenect's USB pump) and by boot
// code are not counted. Sanitizer builds cannot interpose malloc (ASan owns it) and count through
// the sanitizer allocator's hooks instead.
#include <cstdint>

namespace aca::memory {

// Starts counting allocations made by the calling thread.
void arm_allocation_counter();
// Stops counting on the calling thread.
void disarm_allocation_counter();
// Allocations counted on any thread while it was armed (since the program started).
std::uint64_t counted_allocations();
// Every allocation in the process, armed or not (for tests of the counter itself).
std::uint64_t total_allocations();

}  // namespace aca::memory
