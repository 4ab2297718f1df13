// The untracked people's slots: one each while there is room; more people than slots keep the
// nearest ones, the last slot the nearest of the rest, so the nearest of all is never lost.
#include "core/nearest_slots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

namespace aca {
namespace {

TEST(NearestSlots, OneSlotEachWhileThereIsRoom) {
  NearestSlots<int, 4> s;
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.nearest(), -1);
  s.add(7, 0.9);
  s.add(8, 0.4);
  s.add(9, 0.6);
  ASSERT_EQ(s.size(), 3);
  EXPECT_EQ(s[0], 7);
  EXPECT_EQ(s[1], 8);
  EXPECT_EQ(s[2], 9);
  EXPECT_EQ(s.nearest(), 1);
  s.clear();
  EXPECT_TRUE(s.empty());
}

// Every order of arrival of more people than slots: the nearest of all is kept, and so is each
// of the N - 1 nearest; the last slot holds the nearest of everyone else.
TEST(NearestSlots, MorePeopleThanSlotsAreAllCoveredByTheNearest) {
  std::array<double, 7> d = {0.9, 0.2, 1.4, 0.5, 0.3, 1.1, 0.7};
  std::sort(d.begin(), d.end());
  int orders = 0;
  do {
    NearestSlots<double, 4> s;
    for (double x : d) s.add(x, x);
    ASSERT_EQ(s.size(), 4);
    std::array<double, 4> kept{};
    for (int i = 0; i < 4; ++i) kept[static_cast<std::size_t>(i)] = s[i];
    std::sort(kept.begin(), kept.end());
    // The three nearest in their own slots, the fourth the nearest of the four others.
    EXPECT_DOUBLE_EQ(kept[0], 0.2);
    EXPECT_DOUBLE_EQ(kept[1], 0.3);
    EXPECT_DOUBLE_EQ(kept[2], 0.5);
    EXPECT_DOUBLE_EQ(kept[3], 0.7);
    EXPECT_DOUBLE_EQ(s.distance_m(s.nearest()), 0.2);
    ++orders;
  } while (std::next_permutation(d.begin(), d.end()));
  EXPECT_EQ(orders, 5040);
}

TEST(NearestSlots, OneSlotHoldsTheNearestOfAll) {
  NearestSlots<int, 1> s;
  for (int i = 0; i < 5; ++i) s.add(i, 1.0 - 0.1 * (i % 3));
  ASSERT_EQ(s.size(), 1);
  EXPECT_DOUBLE_EQ(s.distance_m(0), 0.8);
  EXPECT_EQ(s[0], 2);  // the first at that distance stays
}

// A freed slot takes the last one's item; the rest keep theirs.
TEST(NearestSlots, EraseMovesTheLastIntoTheFreedSlot) {
  NearestSlots<int, 4> slots;
  for (int i = 0; i < 3; ++i) slots.add(i, 1.0 + i);
  slots.erase(0);
  ASSERT_EQ(slots.size(), 2);
  EXPECT_EQ(slots[0], 2);
  EXPECT_DOUBLE_EQ(slots.distance_m(0), 3.0);
  EXPECT_EQ(slots[1], 1);
  slots.erase(1);
  ASSERT_EQ(slots.size(), 1);
  EXPECT_EQ(slots[0], 2);
}

}  // namespace
}  // namespace aca
