#include "platform/memory/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "core/rt_state.hpp"
#include "platform/memory/painted_stack.hpp"

namespace aca {
namespace {

// The guard must be able to fail: each kind of allocation is seen while armed.
TEST(AllocCounter, CountsMallocNewAndVectorGrowthWhileArmed) {
  const auto before = memory::counted_allocations();
  memory::arm_allocation_counter();
  void* volatile p = std::malloc(32);  // volatile: the compiler may not elide the pair
  auto q = std::make_unique<int>(3);
  std::vector<double> v(100);
  void* aligned = nullptr;
  EXPECT_EQ(posix_memalign(&aligned, 64, 256), 0);
  memory::disarm_allocation_counter();
  std::free(p);
  std::free(aligned);
  EXPECT_GE(memory::counted_allocations() - before, 4u);
}

TEST(AllocCounter, IgnoresAllocationsWhileDisarmed) {
  const auto before = memory::counted_allocations();
  std::vector<int> v(1000);
  EXPECT_EQ(memory::counted_allocations(), before);
  EXPECT_GT(memory::total_allocations(), 0u);
}

TEST(AllocCounter, CountsOnlyTheArmedThread) {
  const auto before = memory::counted_allocations();
  memory::arm_allocation_counter();
  std::thread other([] { std::vector<int> v(10); });  // the thread's own setup allocates too
  memory::disarm_allocation_counter();
  other.join();
  const auto after_spawn = memory::counted_allocations();
  std::thread([] { std::vector<int> v(10); }).join();  // not armed anywhere
  EXPECT_EQ(memory::counted_allocations(), after_spawn);
  EXPECT_GE(after_spawn, before);
}

TEST(PaintedStack, HighWaterMarkFollowsUse) {
  memory::PaintedStack stack(1 << 20);
  std::string error;
  ASSERT_TRUE(stack.run(
      [](void*) {
        volatile char buffer[200 * 1024];
        for (std::size_t i = 0; i < sizeof buffer; i += 64) buffer[i] = 1;
      },
      nullptr, error))
      << error;
  const auto r = stack.report();
  EXPECT_GE(r.high_water_bytes, 200u * 1024u);
  EXPECT_LT(r.high_water_bytes, 300u * 1024u);
}

}  // namespace

// External linkage, so the compiler cannot drop it.
ACA_RT_STATE std::array<char, 4096> g_probe_state;

namespace {

TEST(RtState, LinkedSectionHoldsTheMarkedObjects) {
  EXPECT_EQ(g_probe_state[100], 0);  // zero-initialised like .bss
  EXPECT_GE(rt_state_bytes(), sizeof g_probe_state);
}

}  // namespace
}  // namespace aca
