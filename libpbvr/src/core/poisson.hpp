// pbvr: Poisson-distributed particle counts from counter-based random numbers.
//
// The opacity-correct mode draws each cell's candidate count from a Poisson
// distribution: Poisson counts of uniformly placed points form a Poisson
// process, and thinning a Poisson process keeps it one, so the first particle
// along every subpixel's frustum has exactly the distribution the volume
// rendering integral describes (a fixed or rounded count would not: it is
// less variable than Poisson, which biases small cells).
//
// Means below 10: inversion by sequential search. Larger means: Hörmann's
// transformed rejection with squeeze (PTRS, 1993), about 1.1 draws per count.
// Only det_math.hpp's functions are used, so CPU and GPU draw the same counts.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/det_math.hpp"
#include "core/hd.hpp"
#include "core/rng.hpp"

namespace pbvr::detail {

/// Uniform doubles for one cell: two per Philox call, counter = draw index.
class CellUniforms {
 public:
  PBVR_HD CellUniforms(std::uint64_t seed, std::uint64_t cell) : seed_(seed), cell_(cell) {}
  PBVR_HD double next() {
    if ((drawn_ & 1) == 0) words_ = randomWords(seed_, cell_, drawn_ >> 1, RandomPurpose::Budget);
    const int half = static_cast<int>(drawn_ & 1) * 2;
    ++drawn_;
    return unitDouble(words_.w[half], words_.w[half + 1]);
  }

 private:
  std::uint64_t seed_, cell_;
  std::uint64_t drawn_ = 0;
  RandomWords words_{};
};

/// ln(n!) : a table below 16, Stirling's series above (error below 1e-15).
PBVR_HD inline double logFactorial(double n) {
  if (n < 16.0) {
    double product = 1.0;
    for (int k = 2; k <= static_cast<int>(n); ++k) product *= k;
    return detLog(product);
  }
  const double m = n + 1.0;  // ln n! = ln Gamma(m)
  const double inv = 1.0 / m, inv2 = inv * inv;
  const double series =
      inv * (1.0 / 12.0 - inv2 * (1.0 / 360.0 - inv2 * (1.0 / 1260.0 - inv2 * (1.0 / 1680.0))));
  return (m - 0.5) * detLog(m) - m + 0.91893853320467274178 + series;
}

/// A cell's mean with what its draws need that does not depend on the seed:
/// a backend that keeps the means (progressive frames differ only in the
/// seed) computes the exponential, or PTRS's square root, divisions and
/// logarithms, once, not once a frame. (On the GPU the draws are bound by
/// the latency of these FP64 chains, and a warp waits for its slowest lane.)
struct PoissonMean {
  double mean;
  // Means in (0, 10): e^-mean, the search's start. Means of 10 and more:
  // PTRS's b = 0.931 + 2.53 sqrt(mean) (its a is one product away).
  double expMinusMeanOrB;
  // Means of 10 and more: PTRS's v_r, ln(mean) and ln(1 / alpha).
  double vr, logMean, logInvAlpha;
};

PBVR_HD inline PoissonMean poissonMean(double mean) {
  if (!(mean > 0.0)) return {mean, 0.0, 0.0, 0.0, 0.0};
  if (mean < 10.0) return {mean, detExp(-mean), 0.0, 0.0, 0.0};
  const double b = 0.931 + 2.53 * ::sqrt(mean);
  return {mean, b, 0.9277 - 3.6224 / (b - 2.0), detLog(mean), detLog(1.1239 + 1.1328 / (b - 3.4))};
}

/// A Poisson(mean) count, mean >= 0, from the cell's own random numbers.
PBVR_HD inline std::uint64_t poissonCount(const PoissonMean& m, std::uint64_t seed,
                                          std::uint64_t cell) {
  const double mean = m.mean;
  if (!(mean > 0.0)) return 0;
  CellUniforms uniform(seed, cell);
  if (mean < 10.0) {
    // The smallest k with u < F(k) = sum_{j<=k} e^-mean mean^j / j!, with
    // no division: scaled by k!, the sum S = k! F(k) grows as S = k S + t,
    // t = e^-mean mean^k, and u < F(k) is u k! < S. (On the GPU an FP64
    // division is a long chain of instructions, and the warp waits for its
    // slowest lane's search.) k! and mean^k stay finite: the tail beyond
    // 100 has probability below 1e-60 for mean < 10, and 100! < 1e158.
    const double u = uniform.next();
    double term = m.expMinusMeanOrB, sum = term, factorial = 1.0, kd = 0.0;
    std::uint64_t k = 0;
    while (u * factorial >= sum && k < 100) {
      ++k;
      kd += 1.0;
      term *= mean;
      factorial *= kd;
      sum = sum * kd + term;
    }
    return k;
  }
  const double b = m.expMinusMeanOrB;
  const double a = -0.059 + 0.02483 * b;
  // Each round accepts with probability above 0.9; 200 rejections in a row
  // (probability below 1e-200) fall back to the rounded mean.
  for (int round = 0; round < 200; ++round) {
    const double u = uniform.next() - 0.5;
    const double v = uniform.next();
    const double us = 0.5 - (u < 0.0 ? -u : u);
    const double k = ::floor((2.0 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= m.vr) return static_cast<std::uint64_t>(k);
    if (k < 0.0 || (us < 0.013 && v > us)) continue;
    if (detLog(v) + m.logInvAlpha - detLog(a / (us * us) + b) <=
        -mean + k * m.logMean - logFactorial(k))
      return static_cast<std::uint64_t>(k);
  }
  return static_cast<std::uint64_t>(::floor(mean + 0.5));
}

PBVR_HD inline std::uint64_t poissonCount(double mean, std::uint64_t seed, std::uint64_t cell) {
  return poissonCount(poissonMean(mean), seed, cell);
}

}  // namespace pbvr::detail
