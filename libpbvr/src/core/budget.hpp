// pbvr: the per-cell particle budget (seed, Eq. 1, weighted by each cell's
// bound).
//
// A cell's count is drawn with the cell's own random numbers, so it depends
// only on (seed, cell id): a subdomain gets the same counts as the whole mesh.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "core/opacity_density.hpp"
#include "core/poisson.hpp"
#include "core/rng.hpp"

namespace pbvr::detail {

// --- counts from the cell bounds (core/particle.hpp cellBound) ------------
//
// A cell's expected candidate count is V * bound * k, clamped at 2^47: k is
// p_max / V_grid in paper mode, f^2 / d in opacity-correct mode
// (core/opacity_density.hpp). The means are summed in 128-bit fixed point (16
// fraction bits), an exact and order-independent sum, so the CPU's threads and
// the GPU's atomics arrive at the same total. In opacity-correct mode, when
// the total exceeds the budget, every mean is scaled by budget / total; in
// paper mode it cannot (bound <= 1, so the total is at most p_max).

inline constexpr double kMaxCellMean = 140737488355328.0;  // 2^47
inline constexpr double kFixedOne = 65536.0;               // 2^16

PBVR_HD inline double cellMean(double volume, double bound, double candidatesPerBoundVolume) {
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

/// What a cell's count is drawn from: its scaled mean, with the part of the
/// draw that does not depend on the seed. Backends keep it while only the
/// seed changes and draw poissonCount(cellPoissonMean(...), seed, cell).
PBVR_HD inline PoissonMean cellPoissonMean(double mean, double scale) {
  return poissonMean(mean * scale);
}

/// A cell's candidates: a Poisson count at its (scaled) mean. The candidates
/// then form a Poisson process, and so do the particles kept by thinning
/// (core/particle.hpp): their expected image is exactly the emission-absorption
/// integral of the density model, which stochastic rounding of the mean (the
/// seed's choice) only approximates where cells are large against a subpixel's
/// frustum.
PBVR_HD inline std::uint64_t cellCandidateCount(double mean, double scale, std::uint64_t seed,
                                                std::uint64_t cell) {
  return poissonCount(cellPoissonMean(mean, scale), seed, cell);
}

}  // namespace pbvr::detail
