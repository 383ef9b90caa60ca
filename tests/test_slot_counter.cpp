// The counter that reserves a warp's slots and candidates in one atomicAdd
// (CUDA count kernel): its split of the 64 bits, and that appending warps
// keeps slots and candidates apart until the candidates would carry.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "core/slot_counter.hpp"

namespace pbvr::detail {
namespace {

TEST(SlotCounter, TheSlotsTakeTheBitsTheMeshsCellsNeed) {
  EXPECT_EQ(SlotCounter::forCells(584'016).candidateBits, 44);  // Dragon
  EXPECT_EQ(SlotCounter::forCells(100'000'000).candidateBits, 37);
  EXPECT_EQ(SlotCounter::forCells(1).candidateBits, 62);
  // Every cell of the mesh drawing fits the slot bits.
  for (const std::int64_t cells : {1ll, 31ll, 32ll, 187'395ll, (1ll << 23) - 1, 1ll << 23}) {
    const SlotCounter counter = SlotCounter::forCells(cells);
    const std::uint64_t full = counter.add(static_cast<unsigned>(cells), counter.candidateMask());
    EXPECT_EQ(counter.slots(full), cells) << cells;
    EXPECT_EQ(counter.candidates(full), counter.candidateMask()) << cells;
  }
  // The largest budget (2^40) fits meshes of up to 2^23 - 2 cells (8.4 million).
  EXPECT_GE(SlotCounter::forCells((1ll << 23) - 2).candidateMask(), std::uint64_t{1} << 40);
}

TEST(SlotCounter, AppendedWarpsGetTheRunningSlotsAndCandidates) {
  const SlotCounter counter = SlotCounter::forCells(600'000);
  std::mt19937_64 generator(3);
  std::uniform_int_distribution<unsigned> drew(1, 32);
  std::uniform_int_distribution<std::uint64_t> drawn(1, 5'000);
  std::uint64_t value = 0, slots = 0, candidates = 0;
  for (int warp = 0; warp < 18'000; ++warp) {
    const unsigned cells = drew(generator);
    const std::uint64_t count = drawn(generator);
    ASSERT_FALSE(counter.carried(value, count));
    const std::uint64_t before = value;
    value += counter.add(cells, count);
    // What the warp reads back: where its slots and candidates begin.
    EXPECT_EQ(counter.slots(before), static_cast<std::int64_t>(slots));
    EXPECT_EQ(counter.candidates(before), candidates);
    slots += cells;
    candidates += count;
  }
  EXPECT_EQ(counter.slots(value), static_cast<std::int64_t>(slots));
  EXPECT_EQ(counter.candidates(value), candidates);
}

TEST(SlotCounter, ACarryOutOfTheCandidatesIsSeen) {
  const SlotCounter counter = SlotCounter::forCells(1000);
  const std::uint64_t nearlyFull = counter.add(7, counter.candidateMask() - 10);
  EXPECT_FALSE(counter.carried(nearlyFull, 10));
  EXPECT_TRUE(counter.carried(nearlyFull, 11));
  // The carry would have counted as a slot: what the kernel must not use.
  EXPECT_EQ(counter.slots(nearlyFull + counter.add(1, 11)), 9);
}

}  // namespace
}  // namespace pbvr::detail
