// Counts and indices past 2^31 and 2^32 (issue 21), in the core functions
// themselves with synthetic inputs, so that nothing of that size is
// allocated: the budget's fixed-point sum past 2^64, Poisson counts at the
// largest cell mean, the slot counter's split at 2^31 - 1 cells, random
// numbers of cell ids and particle indices past 2^32, and subpixel indices of
// the largest image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "backend.hpp"
#include "core/budget.hpp"
#include "core/particle.hpp"
#include "core/projection.hpp"
#include "core/rng.hpp"
#include "core/slot_counter.hpp"
#include "frame_plan.hpp"
#include "pbvr/camera.hpp"

namespace pbvr::detail {
namespace {

constexpr std::uint64_t k2To32 = 1ull << 32;

bool sameWords(const RandomWords& a, const RandomWords& b) {
  return a.w[0] == b.w[0] && a.w[1] == b.w[1] && a.w[2] == b.w[2] && a.w[3] == b.w[3];
}

// 10 cells of 3e13 candidates: 1.97e19 in 16-bit fixed point, past 2^64.
// The carry lands in the high word, the total is 3e14 to double precision,
// and a split into partial sums (threads, atomics) gives the same words.
TEST(StressLargeCounts, TheFixedPointSumCarriesPast2To64) {
  const std::uint64_t fixed = fixedMean(3e13);
  Sum128 sequential, left, right;
  for (int c = 0; c < 10; ++c) {
    sequential.add(fixed);
    (c < 3 ? left : right).add(fixed);
  }
  left.add(right);
  EXPECT_EQ(sequential.hi, 1u);
  EXPECT_EQ(left.hi, sequential.hi);
  EXPECT_EQ(left.lo, sequential.lo);
  EXPECT_NEAR(fixedTotal(sequential.hi, sequential.lo), 3e14, 3e14 * 1e-15);
  // Scaling a total past 2^32 to a budget past 2^32: exact for powers of 2.
  EXPECT_EQ(budgetScale(std::ldexp(1.0, 40), 1ull << 33), std::ldexp(1.0, -7));
  EXPECT_EQ(budgetScale(std::ldexp(1.0, 32), 1ull << 33), 1.0);
}

// A cell mean is clamped at 2^47 (a cell of 1e30 times the budget's volume
// asks for that much), and its Poisson count is drawn in 64 bits: within 6
// standard deviations (6 * 2^23.5) of 2^47.
TEST(StressLargeCounts, TheLargestCellMeanDrawsA64BitCount) {
  EXPECT_EQ(cellMean(1e30, 1.0, 1.0), kMaxCellMean);
  const std::uint64_t count = cellCandidateCount(kMaxCellMean, 1.0, 1, 7);
  EXPECT_NEAR(static_cast<double>(count), kMaxCellMean, 6.0 * std::sqrt(kMaxCellMean));
  EXPECT_EQ(fixedMean(kMaxCellMean), 1ull << 63);  // fits the fixed point's 64 bits
}

// The largest mesh a Scene takes, 2^31 - 1 cells, leaves the candidates 32
// bits: its slots count past int32's range of signed sums, its candidates to
// 2^32 - 1, and a candidate more is seen as a carry, not wrapped into a slot.
TEST(StressLargeCounts, TheSlotCounterSplitsAtTheLargestMesh) {
  const std::int64_t cells = (1ll << 31) - 1;
  const SlotCounter counter = SlotCounter::forCells(cells);
  EXPECT_EQ(counter.candidateBits, 32);
  const std::uint64_t full = counter.add(static_cast<unsigned>(cells), k2To32 - 1);
  EXPECT_EQ(counter.slots(full), cells);
  EXPECT_EQ(counter.candidates(full), k2To32 - 1);
  EXPECT_TRUE(counter.carried(full, 1));
  // A million cells leave 44 bits: the largest budget, 2^40, counts exactly.
  const SlotCounter million = SlotCounter::forCells(1'000'000);
  const std::uint64_t counted = million.add(999'999, 1ull << 40);
  EXPECT_EQ(million.candidates(counted), 1ull << 40);
  EXPECT_EQ(million.slots(counted), 999'999);
}

// The counter holds the cell id's and the particle index's high words: ids
// and indices 2^32 apart draw other numbers, and other particles.
TEST(StressLargeCounts, CellIdsAndIndicesPast2To32DrawTheirOwnNumbers) {
  for (const std::uint64_t low : {0ull, 5ull, 123'456ull}) {
    EXPECT_FALSE(sameWords(randomWords(1, low, 9, RandomPurpose::Particle),
                           randomWords(1, low + k2To32, 9, RandomPurpose::Particle)));
    EXPECT_FALSE(sameWords(randomWords(1, 9, low, RandomPurpose::Particle),
                           randomWords(1, 9, low + k2To32, RandomPurpose::Particle)));
  }
  CellData cell{};
  for (int k = 0; k < 4; ++k) {
    cell.x[k] = k == 1 ? 0.2f : 0.0f;
    cell.y[k] = k == 2 ? 0.2f : 0.0f;
    cell.z[k] = k == 3 ? -1.0f : -2.0f;
    cell.scalar[k] = 0.25f * static_cast<float>(k);
  }
  cell.bound = 1.0;
  const Rgba table[2] = {{1, 1, 1, 1}, {1, 1, 1, 1}};
  Camera camera;
  camera.target = {0.0, 0.0, -1.0};
  const ParticleFrame frame{3, makeTfView(table, 2, 0.0f, 1.0f), makeProjection(camera, 256, 256),
                            kPost, kPaperDensity};
  const ParticleResult a = sampleParticle(cell, frame, 5, 11);
  const ParticleResult b = sampleParticle(cell, frame, 5 + k2To32, 11);
  const ParticleResult c = sampleParticle(cell, frame, 5, 11 + k2To32);
  ASSERT_TRUE(a.inView && b.inView && c.inView);
  EXPECT_NE(a.key, b.key);
  EXPECT_NE(a.key, c.key);
}

// 32768 x 32768 pixels at l = 16: 2^38 subpixels, the last one's index
// computed in 64 bits from int coordinates.
TEST(StressLargeCounts, SubpixelIndicesOfTheLargestImage) {
  FramePlan plan;
  plan.width = plan.height = 32768;
  plan.level = 16;
  EXPECT_EQ(plan.subpixelCount(), 1ull << 38);
  ProjectionView view{};
  view.widthSub = view.heightSub = 32768 * 16;
  EXPECT_EQ(subpixelIndex(view, view.widthSub - 1, view.heightSub - 1), (1ull << 38) - 1);
  EXPECT_EQ(subpixelIndex(view, 0, 4096), 1ull << 31);
}

}  // namespace
}  // namespace pbvr::detail
