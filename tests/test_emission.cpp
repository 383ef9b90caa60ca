// Emission by thinning: a candidate of a cell with bound a (its largest
// opacity) is kept with probability alpha / a, so with a = 1 the kept fraction
// is the opacity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/particle.hpp"

namespace pbvr::detail {
namespace {

struct OneCell {
  std::vector<Rgba> table;
  CellData cell{};
  ParticleFrame frame{};

  OneCell(float alphaAt0, float alphaAt1, const float scalars[4]) {
    table = {{1, 0, 0, alphaAt0}, {0, 0, 1, alphaAt1}};
    const float x[4] = {0, 1, 0, 0}, y[4] = {0, 0, 1, 0}, z[4] = {0, 0, 0, 1};
    for (int k = 0; k < 4; ++k) {
      cell.x[k] = x[k];
      cell.y[k] = y[k];
      cell.z[k] = z[k] + 5.0f;
      cell.scalar[k] = scalars[k];
    }
    cell.bound = 1.0;
    frame.seed = 17;
    frame.tf = {table.data(), 2, 0.0f, 1.0f};
    frame.classification = kPost;
    frame.projection = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, 0.1f, 100.0f,
                        10.0f,     8.0f,      8.0f,      16,        16,   0};
  }

  double emittedFraction(int samples) const {
    int emitted = 0;
    for (int k = 0; k < samples; ++k) emitted += sampleParticle(cell, frame, 3, k).emitted;
    return static_cast<double>(emitted) / samples;
  }
};

TEST(Emission, ConstantOpacityIsTheKeptFraction) {
  const float scalars[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  for (float alpha : {0.0f, 0.05f, 0.3f, 0.9f, 1.0f}) {
    const OneCell c(alpha, alpha, scalars);
    constexpr int kSamples = 200000;
    const double sigma = std::sqrt(alpha * (1.0 - alpha) / kSamples);
    EXPECT_NEAR(c.emittedFraction(kSamples), alpha, 5.0 * sigma + 1e-12) << "alpha " << alpha;
  }
}

TEST(Emission, LinearOpacityGivesItsMeanOverTheCell) {
  // Opacity linear in the scalar and the scalar linear in the cell: the kept
  // fraction is the opacity at the centroid, the mean of the vertex opacities.
  const float scalars[4] = {0.0f, 0.2f, 0.6f, 1.0f};
  const OneCell c(0.0f, 0.8f, scalars);
  constexpr int kSamples = 400000;
  const double mean = 0.8 * (0.0 + 0.2 + 0.6 + 1.0) / 4.0;
  EXPECT_NEAR(c.emittedFraction(kSamples), mean, 5.0 * std::sqrt(mean * (1 - mean) / kSamples));
}

TEST(Emission, PreClassificationUsesInterpolatedVertexOpacity) {
  const float scalars[4] = {0.0f, 0.0f, 1.0f, 1.0f};
  OneCell c(0.2f, 0.6f, scalars);
  c.frame.classification = kPre;
  for (int k = 0; k < 4; ++k) c.cell.color[k] = lookupTf(c.frame.tf, scalars[k]);
  constexpr int kSamples = 200000;
  EXPECT_NEAR(c.emittedFraction(kSamples), 0.4, 5.0 * std::sqrt(0.24 / kSamples));
}

TEST(Emission, TheBoundThinsToAlphaOverIt) {
  // The bound the budget uses (cellMaxOpacity) and the kept fraction alpha / a.
  const float scalars[4] = {0.0f, 0.2f, 0.6f, 1.0f};
  OneCell c(0.0f, 0.8f, scalars);
  const float a = cellMaxOpacity(c.cell, c.frame.tf, kPost);
  EXPECT_FLOAT_EQ(a, 0.8f);
  c.cell.bound = a;
  constexpr int kSamples = 400000;
  const double kept = 0.8 * (0.0 + 0.2 + 0.6 + 1.0) / 4.0 / 0.8;  // the mean opacity over a
  EXPECT_NEAR(c.emittedFraction(kSamples), kept, 5.0 * std::sqrt(kept * (1 - kept) / kSamples));
}

}  // namespace
}  // namespace pbvr::detail
