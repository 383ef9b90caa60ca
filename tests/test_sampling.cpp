// Uniformity of Glassner's fold (seed, Section 3.1), and the two flawed
// methods the seed describes failing the same tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include <Random123/philox.h>

#include "core/rng.hpp"
#include "core/tet_sampling.hpp"
#include "support/chi_square.hpp"

namespace pbvr::detail {
namespace {

using Sampler = std::function<Barycentric(const RandomWords&)>;

Barycentric foldSampler(const RandomWords& r) {
  return glassnerFold(unitOpenFloat(r.w[0]), unitOpenFloat(r.w[1]), unitOpenFloat(r.w[2]));
}

// Flawed method 1: four uniforms divided by their sum (crowds the centre).
Barycentric normalizedSumSampler(const RandomWords& r) {
  float u[4];
  float sum = 0.0f;
  for (int k = 0; k < 4; ++k) sum += (u[k] = unitOpenFloat(r.w[k]));
  return {u[0] / sum, u[1] / sum, u[2] / sum, u[3] / sum};
}

// Flawed method 2: each weight a uniform fraction of what remains
// (crowds the last vertices).
Barycentric remainingMaximumSampler(const RandomWords& r) {
  const float w1 = unitOpenFloat(r.w[0]);
  const float w2 = (1.0f - w1) * unitOpenFloat(r.w[1]);
  const float w3 = (1.0f - w1 - w2) * unitOpenFloat(r.w[2]);
  return {1.0f - w1 - w2 - w3, w1, w2, w3};
}

constexpr int kSamples = 200000;

template <typename Visit>
void drawSamples(const Sampler& sampler, Visit visit) {
  for (int i = 0; i < kSamples; ++i)
    visit(sampler(randomWords(7, 11, static_cast<std::uint64_t>(i), RandomPurpose::Particle)));
}

// Largest chi-square statistic over the four barycentric marginals, each in 20
// bins of equal probability under the uniform law (density 3 (1 - w)^2).
double worstBarycentricChiSquare(const Sampler& sampler, int* dof) {
  constexpr int kBins = 20;
  std::array<std::vector<double>, 4> observed;
  for (auto& bins : observed) bins.assign(kBins, 0.0);
  drawSamples(sampler, [&](const Barycentric& b) {
    const float w[4] = {b.w0, b.w1, b.w2, b.w3};
    for (int k = 0; k < 4; ++k) {
      const double cdf = 1.0 - std::pow(1.0 - std::clamp(double(w[k]), 0.0, 1.0), 3.0);
      observed[k][std::min(kBins - 1, static_cast<int>(cdf * kBins))] += 1.0;
    }
  });
  const std::vector<double> expected(kBins, double(kSamples) / kBins);
  double worst = 0.0;
  for (const auto& bins : observed) worst = std::max(worst, test::chiSquare(bins, expected));
  *dof = kBins - 1;
  return worst;
}

// Volume of the box [lo, hi] inside the simplex x, y, z >= 0, x + y + z <= 1,
// by inclusion-exclusion over the box's upper faces.
double boxInSimplexVolume(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  double volume = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    double sum = 0.0;
    int uppers = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const bool upper = (corner >> axis) & 1;
      uppers += upper;
      sum += upper ? hi[axis] : lo[axis];
    }
    const double slack = std::max(0.0, 1.0 - sum);
    volume += (uppers % 2 ? -1.0 : 1.0) * slack * slack * slack / 6.0;
  }
  return volume;
}

// Chi-square over spatial bins: the unit tetrahedron's coordinates (w1, w2,
// w3) binned in a 6x6x6 voxel grid, each voxel's expected count from its exact
// volume inside the tetrahedron; voxels expecting fewer than 20 samples are
// pooled into one bin.
double spatialChiSquare(const Sampler& sampler, int* dof) {
  constexpr int kCells = 6;
  std::vector<double> observed(kCells * kCells * kCells, 0.0);
  drawSamples(sampler, [&](const Barycentric& b) {
    const float w[3] = {b.w1, b.w2, b.w3};
    int index = 0;
    for (int axis = 0; axis < 3; ++axis)
      index = index * kCells + std::clamp(static_cast<int>(w[axis] * kCells), 0, kCells - 1);
    observed[index] += 1.0;
  });
  std::vector<double> pooledObserved, pooledExpected;
  double restObserved = 0.0, restExpected = 0.0;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j)
      for (int k = 0; k < kCells; ++k) {
        const std::array<double, 3> lo = {double(i) / kCells, double(j) / kCells,
                                          double(k) / kCells};
        const std::array<double, 3> hi = {lo[0] + 1.0 / kCells, lo[1] + 1.0 / kCells,
                                          lo[2] + 1.0 / kCells};
        const double expected = kSamples * 6.0 * boxInSimplexVolume(lo, hi);
        const double count = observed[(i * kCells + j) * kCells + k];
        if (expected >= 20.0) {
          pooledObserved.push_back(count);
          pooledExpected.push_back(expected);
        } else {
          restObserved += count;
          restExpected += expected;
        }
      }
  pooledObserved.push_back(restObserved);
  pooledExpected.push_back(restExpected);
  *dof = static_cast<int>(pooledObserved.size()) - 1;
  return test::chiSquare(pooledObserved, pooledExpected);
}

TEST(Sampling, BoxInSimplexVolumesAddUpToTheTetrahedron) {
  double total = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        total += boxInSimplexVolume({i / 4.0, j / 4.0, k / 4.0},
                                    {(i + 1) / 4.0, (j + 1) / 4.0, (k + 1) / 4.0});
  EXPECT_NEAR(total, 1.0 / 6.0, 1e-15);
}

TEST(Sampling, FoldStaysInsideTheTetrahedron) {
  drawSamples(foldSampler, [](const Barycentric& b) {
    ASSERT_GE(b.w0, -1e-6f);
    ASSERT_GE(b.w1, 0.0f);
    ASSERT_GE(b.w2, 0.0f);
    ASSERT_GE(b.w3, 0.0f);
    ASSERT_NEAR(b.w0 + b.w1 + b.w2 + b.w3, 1.0f, 1e-6f);
  });
}

TEST(Sampling, FoldPassesBarycentricChiSquare) {
  int dof = 0;
  const double chi2 = worstBarycentricChiSquare(foldSampler, &dof);
  EXPECT_LT(chi2, test::chiSquareCritical(dof)) << "dof " << dof;
}

TEST(Sampling, FoldPassesSpatialChiSquare) {
  int dof = 0;
  const double chi2 = spatialChiSquare(foldSampler, &dof);
  EXPECT_GT(dof, 50);
  EXPECT_LT(chi2, test::chiSquareCritical(dof)) << "dof " << dof;
}

// dof is an output of the statistic, so it is computed before the critical value.
void expectBothTestsFail(const Sampler& sampler) {
  int dof = 0;
  const double barycentric = worstBarycentricChiSquare(sampler, &dof);
  EXPECT_GT(barycentric, test::chiSquareCritical(dof));
  const double spatial = spatialChiSquare(sampler, &dof);
  EXPECT_GT(spatial, test::chiSquareCritical(dof));
}

TEST(Sampling, NormalizedSumFailsBothTests) {
  expectBothTestsFail(normalizedSumSampler);
}

TEST(Sampling, RemainingMaximumFailsBothTests) {
  expectBothTestsFail(remainingMaximumSampler);
}

TEST(Sampling, UnitFloatsAreOpenAndUniform) {
  EXPECT_GT(unitOpenFloat(0u), 0.0f);
  EXPECT_LT(unitOpenFloat(0xffffffffu), 1.0f);
  std::vector<double> bins(16, 0.0);
  for (int i = 0; i < kSamples; ++i)
    bins[static_cast<int>(
        16 * unitOpenFloat(randomWords(3, 5, i, RandomPurpose::Particle).w[1]))] += 1.0;
  EXPECT_LT(test::chiSquare(bins, std::vector<double>(16, kSamples / 16.0)),
            test::chiSquareCritical(15));
}

TEST(Sampling, RandomWordsArePureFunctionsOfTheirCounter) {
  const RandomWords a = randomWords(1, 2, 3, RandomPurpose::Particle);
  const RandomWords b = randomWords(1, 2, 3, RandomPurpose::Particle);
  const RandomWords c = randomWords(1, 2, 3, RandomPurpose::Budget);
  const RandomWords d = randomWords(2, 2, 3, RandomPurpose::Particle);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a.w[k], b.w[k]);
  EXPECT_NE(a.w[0], c.w[0]);
  EXPECT_NE(a.w[0], d.w[0]);
}

// The library's Philox rounds (core/particle_math.inl, which the SIMD samplers
// run on lanes) against Random123's own implementation, over counters whose
// words cover the carries of the 32x32 multiplies and of the key schedule.
TEST(Sampling, PhiloxIsRandom123s) {
  std::mt19937_64 rng(2024);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t seed = i < 4 ? ~0ull * static_cast<std::uint64_t>(i & 1) : rng();
    const std::uint64_t cell = i < 4 ? ~0ull * static_cast<std::uint64_t>(i >> 1) : rng();
    const std::uint64_t index = rng();
    const RandomPurpose purpose = i % 2 == 0 ? RandomPurpose::Particle : RandomPurpose::Budget;
    const RandomWords ours = randomWords(seed, cell, index, purpose);
    r123::Philox4x32 generator;
    const r123::Philox4x32::ctr_type counter = {
        {static_cast<std::uint32_t>(cell), static_cast<std::uint32_t>(index),
         static_cast<std::uint32_t>(index >> 32),
         (static_cast<std::uint32_t>(purpose) << 24) ^ static_cast<std::uint32_t>(cell >> 32)}};
    const r123::Philox4x32::key_type key = {
        {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
    const r123::Philox4x32::ctr_type theirs = generator(counter, key);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(ours.w[k], theirs[k]) << "draw " << i << " word " << k;
  }
}

}  // namespace
}  // namespace pbvr::detail
