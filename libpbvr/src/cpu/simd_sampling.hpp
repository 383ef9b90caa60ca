// pbvr: the CPU backend's batched candidate sampling (AVX-512).
//
// sampleParticle (core/particle.hpp) draws one candidate at a time; on the CPU
// most of a frame goes there. The batched sampler runs 16 candidates of one
// cell per step with the same operations in the same order (Philox by 32x32
// multiplies, Glassner's fold as selects, interpolation with separate
// multiplies and adds, the TF lookup as a gather, the opacity test in double
// where the scalar code uses double), so every candidate's result is
// bit-identical to sampleParticle's; the rare candidates that need the
// logarithm of the opacity-correct test are finished by the scalar code.
// The file is compiled with -ffp-contract=off: a fused multiply-add would
// round differently from the scalar code and from the CUDA backend.
//
// Covers post- and pixel-classification (they sample alike) in both density
// models; pre-classification stays on the scalar path.
#pragma once

#include <cstdint>

#include "core/particle.hpp"

namespace pbvr::detail {

/// Candidates per call of a ChunkSampler at most.
inline constexpr int kSimdChunk = 64;

/// The results of up to kSimdChunk consecutive candidates of one cell; bit i
/// of a mask is candidate `firstIndex + i`.
struct SampledChunk {
  std::uint64_t emitted;               // passed the opacity test
  std::uint64_t inView;                // emitted and inside the view
  std::uint64_t subpixel[kSimdChunk];  // where inView
  std::uint64_t key[kSimdChunk];       // where inView
};

/// Samples candidates [firstIndex, firstIndex + count) of cell `cellId`,
/// 1 <= count <= kSimdChunk, as sampleParticle would.
using ChunkSampler = void (*)(const CellData& cell, const ParticleFrame& frame,
                              std::uint64_t cellId, std::uint64_t firstIndex, int count,
                              SampledChunk& out);

/// The batched sampler for a mode on this CPU, or null where there is none
/// (the CPU lacks AVX-512, the build is not for x86-64, or the mode is
/// pre-classification): then use sampleParticle.
ChunkSampler simdChunkSampler(int classification, int density);

}  // namespace pbvr::detail
