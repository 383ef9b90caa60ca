// The per-cell budget (seed, Eq. 1, weighted by the cell bounds): Poisson
// counts at V * bound * k, their exact fixed-point sum and 64-bit totals.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/budget.hpp"
#include "core/rng.hpp"

namespace pbvr::detail {
namespace {

TEST(Budget, ZeroBoundGivesNoCandidates) {
  EXPECT_EQ(cellMean(3.0, 0.0, 1e6), 0.0);
  EXPECT_EQ(cellCandidateCount(cellMean(3.0, 0.0, 1e6), 1.0, 1, 0), 0u);
}

TEST(Budget, CountsBeyond32BitsAreExactInMean) {
  const double mean = 6.0e9;
  const std::uint64_t c = cellCandidateCount(mean, 1.0, 1, 0);
  EXPECT_NEAR(static_cast<double>(c), mean, 6.0 * std::sqrt(mean));
  EXPECT_GT(c, 1ull << 32);
}

TEST(Budget, ExpectedTotalIsTheBudgetWeightedByTheBounds) {
  // Cell volumes spread over 4 decades, as in real meshes, and bounds (the
  // cells' largest opacities in paper mode) between 0 and 1.
  constexpr int kCells = 5000;
  std::vector<double> volume(kCells), bound(kCells);
  double totalVolume = 0.0;
  for (int c = 0; c < kCells; ++c) {
    const RandomWords r = randomWords(99, c, 0, RandomPurpose::Particle);
    volume[c] = std::pow(10.0, 4.0 * unitDouble(r.w[0], r.w[1]));
    bound[c] = c % 5 == 0 ? 0.0 : unitDouble(r.w[2], r.w[3]);
    totalVolume += volume[c];
  }
  const double budget = 123457.0;
  const double perVolume = budget / totalVolume;
  Sum128 sum;
  double expected = 0.0;
  for (int c = 0; c < kCells; ++c) {
    sum.add(fixedMean(cellMean(volume[c], bound[c], perVolume)));
    expected += volume[c] * bound[c] * perVolume;
  }
  // The fixed-point sum truncates each mean to 2^-16.
  EXPECT_NEAR(fixedTotal(sum.hi, sum.lo), expected, kCells / 65536.0);
  EXPECT_LT(expected, budget);
  constexpr int kSeeds = 200;
  double meanTotal = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::uint64_t total = 0;
    for (int c = 0; c < kCells; ++c)
      total += cellCandidateCount(cellMean(volume[c], bound[c], perVolume), 1.0, seed, c);
    meanTotal += static_cast<double>(total) / kSeeds;
  }
  // Poisson: the variance of the total is its mean.
  EXPECT_NEAR(meanTotal, expected, 5.0 * std::sqrt(expected / kSeeds));
}

TEST(Budget, TheScaleCapsTheTotalAtTheBudget) {
  EXPECT_EQ(budgetScale(500.0, 1000), 1.0);
  EXPECT_DOUBLE_EQ(budgetScale(4000.0, 1000), 0.25);
}

TEST(Budget, CountDependsOnlyOnSeedAndCell) {
  EXPECT_EQ(cellCandidateCount(3.7, 1.0, 5, 1234), cellCandidateCount(3.7, 1.0, 5, 1234));
  int differences = 0;
  for (int seed = 0; seed < 64; ++seed)
    differences +=
        cellCandidateCount(3.5, 1.0, seed, 7) != cellCandidateCount(3.5, 1.0, seed + 1000, 7);
  EXPECT_GT(differences, 10);  // other seeds draw differently
}

TEST(Budget, AKeptMeanDrawsTheSameCounts) {
  // Both sides of the search/PTRS switch at 10, zero, the 2^47 clamp, scaled.
  for (const double mean : {0.0, 1e-9, 0.37, 3.5, 9.999999, 10.0, 10.5, 123.4, 6.0e9, kMaxCellMean})
    for (const double scale : {1.0, 0.3})
      for (std::uint64_t seed = 1; seed <= 20; ++seed)
        ASSERT_EQ(poissonCount(cellPoissonMean(mean, scale), seed, 77),
                  cellCandidateCount(mean, scale, seed, 77))
            << mean << " x " << scale << ", seed " << seed;
}

}  // namespace
}  // namespace pbvr::detail
