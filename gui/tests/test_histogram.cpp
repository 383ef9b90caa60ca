// The TF editor's histogram.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pbvr_gui/histogram.hpp"

namespace pbvr::gui {
namespace {

TEST(Histogram, CountsEachValueInItsBinAndTheMaximumInTheLast) {
  const std::vector<float> values{0.0f, 0.1f, 0.26f, 0.5f, 0.99f, 1.0f};
  const Histogram h = computeHistogram(values, 0.0f, 1.0f, 4);
  EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{2, 1, 1, 2}));
  EXPECT_EQ(h.outside, 0u);
}

TEST(Histogram, CountsValuesOutsideTheRangeAndNanApart) {
  const std::vector<float> values{-1.0f, 0.5f, 2.0f, std::numeric_limits<float>::quiet_NaN()};
  const Histogram h = computeHistogram(values, 0.0f, 1.0f, 2);
  EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(h.outside, 3u);
}

TEST(Histogram, HeightsAreLogScaledToThePeak) {
  Histogram h;
  h.counts = {0, 1, 100};
  const std::vector<float> heights = h.heights();
  EXPECT_FLOAT_EQ(heights[0], 0.0f);
  EXPECT_NEAR(heights[1], std::log(2.0) / std::log(101.0), 1e-6);
  EXPECT_FLOAT_EQ(heights[2], 1.0f);
  EXPECT_EQ(Histogram{}.heights().size(), 0u);
}

}  // namespace
}  // namespace pbvr::gui
