#include "core/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace aca::hal {
namespace {

struct Slot {
  std::uint32_t sequence;
  std::array<std::uint32_t, 4096> payload;  // every element == sequence when not torn
};

TripleBuffer<Slot> g_buffer;  // zero-initialised like the backend's static one

TEST(TripleBuffer, EmptyUntilFirstPublish) {
  g_buffer.reset();
  EXPECT_EQ(g_buffer.acquire(), nullptr);
  g_buffer.back().sequence = 7;
  g_buffer.publish();
  const Slot* slot = g_buffer.acquire();
  ASSERT_NE(slot, nullptr);
  EXPECT_EQ(slot->sequence, 7u);
  // Nothing new: the same slot again, still intact.
  EXPECT_EQ(g_buffer.acquire(), slot);
}

TEST(TripleBuffer, ConsumerGetsNewestAndTheProducerNeverWritesItsSlot) {
  g_buffer.reset();
  EXPECT_NE(&g_buffer.back(), nullptr);
  g_buffer.back().sequence = 1;
  g_buffer.publish();
  g_buffer.back().sequence = 2;
  g_buffer.publish();
  const Slot* front = g_buffer.acquire();
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->sequence, 2u);  // 1 was superseded before the consumer looked
  for (int i = 0; i < 5; ++i) {
    EXPECT_NE(&g_buffer.back(), front);
    g_buffer.back().sequence = 3 + i;
    g_buffer.publish();
  }
  EXPECT_EQ(g_buffer.acquire()->sequence, 7u);
}

TEST(TripleBuffer, ConcurrentReadsAreNeverTornAndNeverGoBack) {
  g_buffer.reset();
  constexpr std::uint32_t kFrames = 20000;
  std::thread producer([] {
    for (std::uint32_t seq = 1; seq <= kFrames; ++seq) {
      Slot& slot = g_buffer.back();
      slot.sequence = seq;
      slot.payload.fill(seq);
      g_buffer.publish();
    }
  });
  std::uint32_t last = 0;
  std::uint32_t torn = 0;
  std::uint32_t distinct = 0;
  while (last < kFrames) {
    const Slot* slot = g_buffer.acquire();
    if (slot == nullptr) continue;
    ASSERT_GE(slot->sequence, last);
    if (slot->sequence != last) ++distinct;
    last = slot->sequence;
    for (std::uint32_t v : slot->payload) torn += v != last ? 1 : 0;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_GT(distinct, 1u);
}

}  // namespace
}  // namespace aca::hal
