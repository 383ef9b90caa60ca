// ExactSum: the order-independent, correctly rounded sum behind V_grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/exact_sum.hpp"

namespace pbvr {
namespace {

double exactSum(const std::vector<double>& values) {
  ExactSum sum;
  for (double v : values) sum.add(v);
  return sum.value();
}

TEST(ExactSum, RoundsOnceToNearestEven) {
  const double big = 9007199254740992.0;               // 2^53: the last integer step of 1
  EXPECT_EQ(exactSum({big, 1.0, 1.0}), big + 2.0);     // a double sum drops both ones
  EXPECT_EQ(exactSum({big, 1.0}), big);                // a tie: to even
  EXPECT_EQ(exactSum({big + 2.0, 1.0}), big + 4.0);    // a tie: to even
  EXPECT_EQ(exactSum({big, 1.0, 1e-300}), big + 2.0);  // above the tie
  EXPECT_EQ(exactSum({}), 0.0);
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(exactSum({tiny, tiny, tiny}), 3 * tiny);
  const double most = std::numeric_limits<double>::max();
  EXPECT_EQ(exactSum({most, most}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(exactSum({0.5, 0.25, 1e10}), 1e10 + 0.75);
}

TEST(ExactSum, DoesNotDependOnTheOrderOrTheSplit) {
  std::mt19937_64 random(3);
  std::vector<double> values;
  for (int k = 0; k < 5000; ++k)
    values.push_back(std::ldexp(std::uniform_real_distribution<double>(0.0, 1.0)(random),
                                static_cast<int>(random() % 80) - 40));
  const double forward = exactSum(values);
  std::shuffle(values.begin(), values.end(), random);
  EXPECT_EQ(exactSum(values), forward);
  // Parts summed apart and added, as ranks do (through the limbs).
  ExactSum a, b;
  for (std::size_t k = 0; k < values.size(); ++k) (k % 3 == 0 ? a : b).add(values[k]);
  ExactSum total = ExactSum::fromLimbs(b.limbs());
  total.add(a);
  EXPECT_EQ(total.value(), forward);
  // Close to the long double sum (not equal: that one rounds at every step).
  long double reference = 0.0L;
  for (double v : values) reference += v;
  EXPECT_NEAR(forward, static_cast<double>(reference), 1e-15 * forward);
}

TEST(ExactSum, RefusesNegativeAndNonFiniteValues) {
  ExactSum sum;
  EXPECT_THROW(sum.add(-1.0), InvalidArgumentError);
  EXPECT_THROW(sum.add(std::numeric_limits<double>::quiet_NaN()), InvalidArgumentError);
  EXPECT_THROW(sum.add(std::numeric_limits<double>::infinity()), InvalidArgumentError);
  EXPECT_EQ(sum.value(), 0.0);
}

}  // namespace
}  // namespace pbvr
