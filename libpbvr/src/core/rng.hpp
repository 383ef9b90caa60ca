// pbvr: counter-based random numbers.
//
// Every random number is a pure function of (frame seed, global cell id,
// particle index, purpose): Philox4x32-10 from Random123, keyed by the seed,
// with the rest as the counter. No generator state exists, so the CPU and CUDA
// backends, any thread count and any MPI decomposition draw the same numbers.
#pragma once

#include <cstdint>

#include <Random123/philox.h>

#include "core/hd.hpp"

namespace pbvr::detail {

enum class RandomPurpose : std::uint32_t {
  Budget = 1,    // a cell's Poisson candidate count
  Particle = 2,  // position (3 numbers) and emission test (1 number)
};

struct RandomWords {
  std::uint32_t w[4];
};

PBVR_HD inline RandomWords randomWords(std::uint64_t seed, std::uint64_t cell, std::uint64_t index,
                                       RandomPurpose purpose) {
  r123::Philox4x32 generator;
  r123::Philox4x32::ctr_type counter = {
      {static_cast<std::uint32_t>(cell), static_cast<std::uint32_t>(index),
       static_cast<std::uint32_t>(index >> 32),
       (static_cast<std::uint32_t>(purpose) << 24) ^ static_cast<std::uint32_t>(cell >> 32)}};
  r123::Philox4x32::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const r123::Philox4x32::ctr_type out = generator(counter, key);
  return {{out[0], out[1], out[2], out[3]}};
}

/// A float in the open interval (0, 1): odd multiples of 2^-24, exact in float.
PBVR_HD inline float unitOpenFloat(std::uint32_t word) {
  return static_cast<float>((word >> 8) | 1u) * (1.0f / 16777216.0f);
}

/// A double in [0, 1) with 53 random bits.
PBVR_HD inline double unitDouble(std::uint32_t high, std::uint32_t low) {
  const std::uint64_t bits =
      (static_cast<std::uint64_t>(high) << 21) ^ static_cast<std::uint64_t>(low >> 11);
  return static_cast<double>(bits & ((1ull << 53) - 1)) * (1.0 / 9007199254740992.0);
}

}  // namespace pbvr::detail
