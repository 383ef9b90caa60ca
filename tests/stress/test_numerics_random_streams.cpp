// The random streams of neighbouring cells, consecutive seeds (the frames of
// a progressive run) and consecutive particles are uncorrelated (issue 21).
//
// The statistic: Pearson's r of N pairs. For independent streams of finite
// variance, sqrt(N) r tends to a standard normal (central limit theorem), so
// r has standard deviation 1 / sqrt(N); with N = 200,000 the bound
// 5 / sqrt(N) = 0.011 is exceeded by chance with probability 5.7e-7 for a
// pair of streams, 2.3e-5 for the 40 pairs below. The seeds are fixed, so the
// test is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>

#include "core/poisson.hpp"
#include "core/rng.hpp"

namespace pbvr::detail {
namespace {

constexpr int kN = 200'000;
const double kBound = 5.0 / std::sqrt(static_cast<double>(kN));

// Pearson's r of (x(i), y(i)) for i in [0, kN).
double pearson(const std::function<double(int)>& x, const std::function<double(int)>& y) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int i = 0; i < kN; ++i) {
    const double a = x(i), b = y(i);
    sx += a;
    sy += b;
    sxx += a * a;
    syy += b * b;
    sxy += a * b;
  }
  const double n = kN;
  return (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
}

// Word `word` of the particle stream of (seed, cell) at index `index`, as the
// sampler turns it into a uniform (core/particle_math.inl's unitOpen).
double particleUniform(std::uint64_t seed, std::uint64_t cell, std::uint64_t index, int word) {
  return unitOpenFloat(randomWords(seed, cell, index, RandomPurpose::Particle).w[word]);
}

TEST(NumericsRandomStreams, NeighbouringCellsAreUncorrelated) {
  for (const std::uint64_t cell : {0ull, 1000ull, (1ull << 31) - 2}) {
    SCOPED_TRACE(cell);
    for (int word = 0; word < 4; ++word)
      EXPECT_LT(std::abs(pearson([&](int i) { return particleUniform(7, cell, i, word); },
                                 [&](int i) { return particleUniform(7, cell + 1, i, word); })),
                kBound)
          << "word " << word;
  }
}

TEST(NumericsRandomStreams, ConsecutiveSeedsAreUncorrelated) {
  for (const std::uint64_t seed : {1ull, 41ull, (1ull << 32) - 1}) {
    SCOPED_TRACE(seed);
    for (int word = 0; word < 4; ++word)
      EXPECT_LT(std::abs(pearson([&](int i) { return particleUniform(seed, 5, i, word); },
                                 [&](int i) { return particleUniform(seed + 1, 5, i, word); })),
                kBound)
          << "word " << word;
  }
}

// Consecutive particles of one cell, and the words of one draw (Glassner's
// fold takes three of them for one point, the thinning test the fourth).
TEST(NumericsRandomStreams, ConsecutiveParticlesAndTheWordsOfADrawAreUncorrelated) {
  for (int word = 0; word < 4; ++word)
    EXPECT_LT(std::abs(pearson([&](int i) { return particleUniform(3, 9, i, word); },
                               [&](int i) { return particleUniform(3, 9, i + 1, word); })),
              kBound)
        << "word " << word;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      EXPECT_LT(std::abs(pearson([&](int i) { return particleUniform(3, 9, i, a); },
                                 [&](int i) { return particleUniform(3, 9, i, b); })),
                kBound)
          << "words " << a << ", " << b;
}

// The budget's uniforms (CellUniforms, one stream per cell and seed) and the
// Poisson counts drawn from them: cell c against cell c + 1, and each cell
// against itself in the next frame's seed.
TEST(NumericsRandomStreams, TheBudgetsStreamsAndCountsAreUncorrelated) {
  EXPECT_LT(std::abs(pearson([](int c) { return CellUniforms(5, c).next(); },
                             [](int c) { return CellUniforms(5, c + 1).next(); })),
            kBound);
  EXPECT_LT(std::abs(pearson([](int c) { return CellUniforms(5, c).next(); },
                             [](int c) { return CellUniforms(6, c).next(); })),
            kBound);
  const PoissonMean mean = poissonMean(3.5);     // the inversion branch
  const PoissonMean large = poissonMean(250.0);  // the rejection branch
  for (const PoissonMean& m : {mean, large}) {
    SCOPED_TRACE(m.mean);
    EXPECT_LT(std::abs(pearson([&](int c) { return static_cast<double>(poissonCount(m, 5, c)); },
                               [&](int c) { return static_cast<double>(poissonCount(m, 6, c)); })),
              kBound);
    EXPECT_LT(
        std::abs(pearson([&](int c) { return static_cast<double>(poissonCount(m, 5, c)); },
                         [&](int c) { return static_cast<double>(poissonCount(m, 5, c + 1)); })),
        kBound);
  }
}

// The statistic sees a correlation of the size it bounds: a stream mixed
// with 2% of its neighbour's (r = 0.02 / sqrt(0.98^2 + 0.02^2) = 0.02).
TEST(NumericsRandomStreams, TheBoundDetectsACorrelationOf2Percent) {
  const double r =
      pearson([](int i) { return particleUniform(7, 0, i, 0); },
              [](int i) {
                return 0.98 * particleUniform(7, 1, i, 0) + 0.02 * particleUniform(7, 0, i, 0);
              });
  EXPECT_GT(r, kBound);
}

}  // namespace
}  // namespace pbvr::detail
