// pbvr: the CPU backend's batched candidate sampling (AVX-512, or AVX2).
//
// sampleParticle (core/particle.hpp) draws one candidate at a time; on the CPU
// most of a frame goes there. The batched sampler runs 16 candidates per step
// (of one cell or of up to 16, see CellSlots): the same templates of
// core/particle_math.inl, instantiated for SIMD lanes instead of one float,
// so every candidate's result is bit-identical to sampleParticle's; the rare
// candidates that need the logarithm of the opacity-correct test are finished
// by the scalar code. The files are compiled with -ffp-contract=off: a fused
// multiply-add would round differently from the scalar code and from the CUDA
// backend.
//
// Covers every classification in both density models: post- and
// pixel-classification sample alike (the TF's opacity at the interpolated
// scalar, whose bits are the payload); pre-classification interpolates the
// corners' RGBA instead and packs the colour as packRgb8 does. Chosen at run
// time: AVX-512 (simd_sampling_avx512.cpp) where the CPU has it, else AVX2 as
// two halves of 8 lanes (simd_sampling_avx2.cpp: many AMD and older Intel CPUs
// have no AVX-512), else the scalar code (simd_dispatch.cpp chooses). What the
// two ISAs do alike around the math is cpu/simd_batch.inl. The library still
// runs on any x86-64 CPU, and builds elsewhere.
#pragma once

#include <cstdint>

#include "core/particle.hpp"
#include "cpu/simd_isa.hpp"

namespace pbvr::detail {

/// Candidates per batch: one AVX-512 register of 32-bit lanes, two of AVX2.
inline constexpr int kSimdLanes = 16;

/// The corners of up to kSimdLanes cells, one slot each and transposed
/// (x[corner][slot]), so that a batch can mix the candidates of several cells:
/// most cells have fewer than 16.
struct alignas(64) CellSlots {
  float x[4][kSimdLanes], y[4][kSimdLanes], z[4][kSimdLanes], scalar[4][kSimdLanes];
  /// Pre-classification only: the corners' RGBA, color[channel r, g, b, a][corner][slot].
  float color[4][4][kSimdLanes];
  double bound[kSimdLanes];          // CellData::bound
  std::uint64_t cellId[kSimdLanes];  // global cell id
  int count = 0;                     // slots in use

  /// Stores `cell` in the next slot and returns that slot. Its colours only
  /// under pre-classification, the one mode that reads them: the others do
  /// not pay for copying them.
  int add(const CellData& cell, std::uint64_t id, ClassificationMode classification) {
    const int slot = count++;
    for (int corner = 0; corner < 4; ++corner) {
      x[corner][slot] = cell.x[corner];
      y[corner][slot] = cell.y[corner];
      z[corner][slot] = cell.z[corner];
      scalar[corner][slot] = cell.scalar[corner];
      if (classification == kPre) {
        color[0][corner][slot] = cell.color[corner].r;
        color[1][corner][slot] = cell.color[corner].g;
        color[2][corner][slot] = cell.color[corner].b;
        color[3][corner][slot] = cell.color[corner].a;
      }
    }
    bound[slot] = cell.bound;
    cellId[slot] = id;
    return slot;
  }

  /// The per-slot values of one corner value at corner k.
  const float* corners(CornerValue value, int k) const {
    switch (value) {
      case kCornerX:
        return x[k];
      case kCornerY:
        return y[k];
      case kCornerZ:
        return z[k];
      case kCornerScalar:
        return scalar[k];
      case kCornerRed:
        return color[0][k];
      case kCornerGreen:
        return color[1][k];
      case kCornerBlue:
        return color[2][k];
      case kCornerAlpha:
        break;
    }
    return color[3][k];
  }
};

/// Which candidate each lane draws: candidate `index[lane]` of the cell in
/// slot `slot[lane]`. Lanes [count, kSimdLanes) are ignored.
struct alignas(64) CandidateLanes {
  std::int32_t slot[kSimdLanes];
  std::uint64_t index[kSimdLanes];
  int count = 0;
};

/// Per lane, what sampleParticle returns; bit `lane` of the masks.
struct alignas(64) LaneResults {
  std::uint64_t subpixel[kSimdLanes];  // where inView
  std::uint64_t key[kSimdLanes];       // where inView
  std::uint32_t emitted;               // passed the opacity test
  std::uint32_t inView;                // emitted and inside the view
};

/// Samples the candidates of `lanes` (1 <= lanes.count <= kSimdLanes) as
/// sampleParticle(cell of the slot, frame, its cell id, index) would.
using BatchSampler = void (*)(const CellSlots& cells, const CandidateLanes& lanes,
                              const ParticleFrame& frame, LaneResults& out);

/// The batched sampler of `isa` for a mode, or null for kScalar and where the
/// build has no code for `isa`. The caller checks cpuRunsSimdIsa(isa) first:
/// the tests call each one explicitly.
BatchSampler batchSamplerFor(SimdIsa isa, ClassificationMode classification, DensityMode density);

/// The AVX-512 (simd_sampling.cpp) and AVX2 (simd_sampling_avx2.cpp) samplers
/// of a mode, for batchSamplerFor (simd_dispatch.cpp); null in a build not
/// for x86-64.
BatchSampler avx512BatchSampler(ClassificationMode classification, DensityMode density);
BatchSampler avx2BatchSampler(ClassificationMode classification, DensityMode density);

}  // namespace pbvr::detail
