// Deterministic log/exp and the Poisson counts of the opacity-correct mode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/det_math.hpp"
#include "core/poisson.hpp"
#include "support/chi_square.hpp"

namespace pbvr::detail {
namespace {

double ulpError(double value, double exact) {
  return std::abs(value - exact) / (std::nextafter(std::abs(exact), INFINITY) - std::abs(exact));
}

TEST(DetMath, LogAndExpAreWithinTwoUlpOfLibm) {
  std::mt19937_64 generator(5);
  std::uniform_real_distribution<double> exponent(-740.0, 709.0);
  double worstLog = 0.0, worstExp = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = std::exp(exponent(generator));
    if (std::log(x) != 0.0) worstLog = std::max(worstLog, ulpError(detLog(x), std::log(x)));
    const double y = exponent(generator);
    if (std::exp(y) > std::numeric_limits<double>::min())
      worstExp = std::max(worstExp, ulpError(detExp(y), std::exp(y)));
  }
  EXPECT_LE(worstLog, 2.0);
  EXPECT_LE(worstExp, 2.0);
}

TEST(DetMath, EdgeCases) {
  EXPECT_EQ(detLog(1.0), 0.0);
  EXPECT_EQ(detLog(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(detLog(-1.0)));
  EXPECT_NEAR(detLog(1e-310), std::log(1e-310), 1e-12);  // subnormal input
  EXPECT_EQ(detExp(-800.0), 0.0);
  EXPECT_EQ(detExp(800.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(detExp(0.0), 1.0);
}

// Chi-square of the counts against the Poisson pmf, tails pooled, for means
// on both sides of the switch from inversion to PTRS at 10.
TEST(PoissonCount, FollowsThePoissonDistribution) {
  for (double mean : {0.05, 0.8, 4.0, 9.9, 10.0, 37.5, 2500.0}) {
    SCOPED_TRACE(mean);
    constexpr int kCells = 100000;
    const int lo = static_cast<int>(std::max(0.0, std::floor(mean - 4.0 * std::sqrt(mean))));
    const int hi = static_cast<int>(std::ceil(mean + 4.0 * std::sqrt(mean))) + 1;
    // Bins: below lo, each of lo..hi, above hi.
    std::vector<double> observed(hi - lo + 3, 0.0), expected(hi - lo + 3, 0.0);
    double sum = 0.0;
    for (int c = 0; c < kCells; ++c) {
      const auto k = static_cast<int>(poissonCount(mean, 99, static_cast<std::uint64_t>(c)));
      sum += k;
      observed[k < lo ? 0 : (k > hi ? hi - lo + 2 : k - lo + 1)] += 1.0;
    }
    double below = 0.0, inside = 0.0;
    for (int k = 0; k <= hi; ++k) {
      const double p = std::exp(-mean + k * std::log(mean) - std::lgamma(k + 1.0));
      if (k < lo)
        below += p;
      else
        expected[k - lo + 1] = p * kCells, inside += p;
    }
    expected[0] = below * kCells;
    expected.back() = (1.0 - below - inside) * kCells;
    // Pool bins expected to hold fewer than 5 counts into their neighbours.
    std::vector<double> o, e;
    double oAcc = 0.0, eAcc = 0.0;
    for (std::size_t i = 0; i < observed.size(); ++i) {
      oAcc += observed[i];
      eAcc += expected[i];
      if (eAcc >= 5.0) {
        o.push_back(oAcc);
        e.push_back(eAcc);
        oAcc = eAcc = 0.0;
      }
    }
    if (!o.empty()) o.back() += oAcc, e.back() += eAcc;
    ASSERT_GE(o.size(), 2u);
    EXPECT_LT(test::chiSquare(o, e), test::chiSquareCritical(static_cast<int>(o.size()) - 1));
    EXPECT_NEAR(sum / kCells, mean, 5.0 * std::sqrt(mean / kCells));
  }
}

TEST(PoissonCount, HugeAndZeroMeans) {
  EXPECT_EQ(poissonCount(0.0, 1, 1), 0u);
  EXPECT_EQ(poissonCount(-3.0, 1, 1), 0u);
  const double mean = 3e11;
  double sum = 0.0;
  for (int c = 0; c < 1000; ++c) sum += static_cast<double>(poissonCount(mean, 1, c));
  EXPECT_NEAR(sum / 1000.0, mean, 5.0 * std::sqrt(mean / 1000.0));
}

TEST(PoissonCount, DependsOnlyOnSeedAndCell) {
  EXPECT_EQ(poissonCount(123.4, 7, 42), poissonCount(123.4, 7, 42));
  int differing = 0;
  for (int c = 0; c < 100; ++c) differing += poissonCount(123.4, 7, c) != poissonCount(123.4, 8, c);
  EXPECT_GT(differing, 80);
}

}  // namespace
}  // namespace pbvr::detail
