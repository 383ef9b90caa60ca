// pbvr: batched candidate sampling with AVX-512 (see simd_sampling.hpp):
// core/particle_math.inl's sampleLanes on 16-float lanes
// (cpu/lanes_avx512.inl), with cpu/simd_batch.inl around it. This file holds
// only what is particular to the ISA: how a lane finds its cell's values among
// the batch's 16 slots (one permute) and its candidate's index. Compiled with -ffp-contract=off
// (libpbvr/CMakeLists.txt): a fused multiply-add would round differently from the scalar lane.
#include "cpu/simd_sampling.hpp"

#include "cpu/simd_x86.hpp"

#if defined(PBVR_SIMD_X86)
// The ISA for this file's functions only (the dispatch calls them on CPUs
// that have it): GCC's pragma, or clang's equivalent.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
#endif
namespace pbvr::detail::avx512 {
namespace lane_math = ::pbvr::detail::avx512;

// The order matters, and is not sorted: the lane types,
#include "cpu/lanes_avx512.inl"
#define PBVR_LANES_INLINE inline __attribute__((always_inline))
// the math over these lanes:
#include "core/particle_math.inl"
#undef PBVR_LANES_INLINE
template <ClassificationMode Classification, DensityMode Density>
void sampleWithModes(const CellSlots& cells, const CandidateLanes& lanes,
                     const ParticleFrame& frame, LaneResults& out);
// then what both ISAs do around the math (it calls sampleWithModes, below).
#include "cpu/simd_batch.inl"

namespace {

/// The low (or high) 32-bit words of 16 64-bit values.
inline __m512i words(const std::uint64_t* values, __mmask16 lanes, bool high) {
  __m512i a = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(lanes), values);
  __m512i b = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(lanes >> 8), values + 8);
  if (high) {
    a = _mm512_srli_epi64(a, 32);
    b = _mm512_srli_epi64(b, 32);
  }
  return _mm512_inserti64x4(_mm512_castsi256_si512(_mm512_cvtepi64_epi32(a)),
                            _mm512_cvtepi64_epi32(b), 1);
}

/// The cells of a batch as sampleLanes reads them: each lane's slot's values.
struct SlotCells {
  const CellSlots& cells;
  __m512i slot;

  F16 corner(CornerValue value, int k) const {
    return F16{_mm512_permutexvar_ps(slot, _mm512_load_ps(cells.corners(value, k)))};
  }
  /// float(bound), as _mm512_cvtpd_ps rounds it.
  F16 paperBound() const {
    const __m512 boundTable = _mm512_castpd_ps(_mm512_insertf64x4(
        _mm512_castps_pd(_mm512_castps256_ps512(_mm512_cvtpd_ps(_mm512_load_pd(cells.bound)))),
        _mm256_castps_pd(_mm512_cvtpd_ps(_mm512_load_pd(cells.bound + 8))), 1));
    return F16{_mm512_permutexvar_ps(slot, boundTable)};
  }
  U16 cellIdLow() const { return cellIdWords(false); }
  U16 cellIdHigh() const { return cellIdWords(true); }
  /// The bounds of lanes [8 * part, 8 * part + 8).
  D8 bound(int part) const {
    return D8{_mm512_permutex2var_pd(_mm512_load_pd(cells.bound),
                                     _mm512_cvtepi32_epi64(half(slot, part)),
                                     _mm512_load_pd(cells.bound + 8))};
  }

 private:
  U16 cellIdWords(bool high) const {
    const __mmask16 allSlots = static_cast<__mmask16>((1u << cells.count) - 1u);
    return U16{_mm512_permutexvar_epi32(slot, words(cells.cellId, allSlots, high))};
  }
};

M16 keepCandidates(const SlotCells& cells, const ProjectionView& v, F16 alpha, F16 depth,
                   F16 distance, F16 u, M16 candidates) {
  return keepByParts(cells, v, alpha, depth, distance, u, candidates);
}

}  // namespace

template <ClassificationMode Classification, DensityMode Density>
void sampleWithModes(const CellSlots& cells, const CandidateLanes& lanes,
                     const ParticleFrame& frame, LaneResults& out) {
  const __mmask16 valid = static_cast<__mmask16>((1u << lanes.count) - 1u);
  const SlotCells slotCells{cells, _mm512_maskz_loadu_epi32(valid, lanes.slot)};
  const SampledLanes<F16> s = lane_math::sampleLanes<F16>(
      slotCells, U16{words(lanes.index, valid, false)}, U16{words(lanes.index, valid, true)},
      M16{valid}, frame, FixedModes<Classification, Density>{});
  out.emitted = laneBits(s.emitted);
  out.inView = laneBits(s.inView);
  if (out.inView != 0) storeKeys(s, frame.projection, 0, out);
}

}  // namespace pbvr::detail::avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

namespace pbvr::detail {

BatchSampler avx512BatchSampler(ClassificationMode classification, DensityMode density) {
#if defined(PBVR_SIMD_X86)
  return avx512::batchSampler(classification, density);
#else
  (void)classification;
  (void)density;
  return nullptr;
#endif
}

}  // namespace pbvr::detail
