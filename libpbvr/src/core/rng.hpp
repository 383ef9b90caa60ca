// pbvr: counter-based random numbers.
//
// Every random number is a pure function of (frame seed, global cell id,
// particle index, purpose): Philox4x32-10 (the algorithm of Random123, whose
// own implementation the tests compare against), keyed by the seed, with the
// rest as the counter. No generator state exists, so the CPU and CUDA
// backends, any thread count and any MPI decomposition draw the same numbers.
// The rounds are core/particle_math.inl's philoxRounds, which the SIMD samplers
// run on lanes of counters.
#pragma once

#include <cstdint>

#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/particle_math.hpp"

namespace pbvr::detail {

struct RandomWords {
  std::uint32_t w[4];
};

PBVR_HD inline RandomWords randomWords(std::uint64_t seed, std::uint64_t cell, std::uint64_t index,
                                       RandomPurpose purpose) {
  RandomWords out{
      {static_cast<std::uint32_t>(cell), static_cast<std::uint32_t>(index),
       static_cast<std::uint32_t>(index >> 32),
       (static_cast<std::uint32_t>(purpose) << 24) ^ static_cast<std::uint32_t>(cell >> 32)}};
  philoxRounds(out.w, static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32));
  return out;
}

/// A float in the open interval (0, 1): odd multiples of 2^-24, exact in float.
PBVR_HD inline float unitOpenFloat(std::uint32_t word) {
  return unitOpen<float>(word);
}

/// A double in [0, 1) with 53 random bits.
PBVR_HD inline double unitDouble(std::uint32_t high, std::uint32_t low) {
  const std::uint64_t bits =
      (static_cast<std::uint64_t>(high) << 21) ^ static_cast<std::uint64_t>(low >> 11);
  return static_cast<double>(bits & ((1ull << 53) - 1)) * (1.0 / 9007199254740992.0);
}

}  // namespace pbvr::detail
