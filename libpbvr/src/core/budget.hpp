// pbvr: the per-cell particle budget (seed, Eq. 1).
//
// p_cell = V_cell / V_grid * p_max in double; the fractional part becomes one
// more particle with probability equal to it, so E[p_cell] is exact and the
// expected total is exactly p_max. The rounding uses the cell's own random
// number, so a cell's count depends only on (seed, cell id): a subdomain gets
// the same counts as the whole mesh.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "core/poisson.hpp"
#include "core/rng.hpp"

namespace pbvr::detail {

/// `expected` = V_cell * (p_max / V_grid), >= 0.
PBVR_HD inline std::uint64_t cellParticleCount(double expected, std::uint64_t seed,
                                               std::uint64_t cell) {
  const double whole = ::floor(expected);
  const double fraction = expected - whole;
  std::uint64_t count = static_cast<std::uint64_t>(whole);
  if (fraction > 0.0) {
    const RandomWords r = randomWords(seed, cell, 0, RandomPurpose::Budget);
    if (unitDouble(r.w[0], r.w[1]) < fraction) ++count;
  }
  return count;
}

// --- opacity-correct mode -------------------------------------------------
//
// A cell's expected candidate count is V * g * f^2 / d (core/opacity_density.hpp),
// clamped at 2^47. When their sum exceeds the budget, every mean is scaled by
// budget / sum. The sum is taken in 128-bit fixed point (16 fraction bits), an
// exact and order-independent sum, so the CPU's threads and the GPU's atomics
// arrive at the same scale and hence the same counts.

inline constexpr double kMaxCellMean = 140737488355328.0;  // 2^47
inline constexpr double kFixedOne = 65536.0;               // 2^16

PBVR_HD inline double opacityCellMean(double volume, double bound,
                                      double candidatesPerBoundVolume) {
  const double mean = volume * bound * candidatesPerBoundVolume;
  return mean < kMaxCellMean ? mean : kMaxCellMean;
}

PBVR_HD inline std::uint64_t fixedMean(double mean) {
  return mean > 0.0 ? static_cast<std::uint64_t>(mean * kFixedOne) : 0;
}

/// A 128-bit unsigned sum in two words; addition with carry is exact, so any
/// order of additions gives the same result.
struct Sum128 {
  std::uint64_t hi = 0, lo = 0;
  PBVR_HD void add(std::uint64_t value) {
    lo += value;
    if (lo < value) ++hi;
  }
  PBVR_HD void add(const Sum128& other) {
    add(other.lo);
    hi += other.hi;
  }
};

/// The 128-bit fixed-point sum (hi * 2^64 + lo) as a count of candidates.
PBVR_HD inline double fixedTotal(std::uint64_t hi, std::uint64_t lo) {
  return (static_cast<double>(hi) * 18446744073709551616.0 + static_cast<double>(lo)) / kFixedOne;
}

/// The factor every cell mean is multiplied by: 1 unless the budget binds.
PBVR_HD inline double budgetScale(double totalMean, std::uint64_t budget) {
  const double cap = static_cast<double>(budget);
  return totalMean > cap ? cap / totalMean : 1.0;
}

}  // namespace pbvr::detail
