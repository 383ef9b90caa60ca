// pbvr: batched candidate sampling with AVX2, for CPUs without AVX-512 (see
// simd_sampling.hpp): core/particle_math.inl's sampleLanes on 8-float lanes
// (cpu/lanes_avx2.inl), over the batch's two halves (a second half with no
// lanes is skipped), with cpu/simd_batch.inl around it. This file holds only
// what is particular to the ISA: how a lane finds its cell's values among the
// batch's 16 slots (two permutes and a blend) and its candidate's index. Target "avx2" only, not
// "fma", and compiled with -ffp-contract=off (libpbvr/CMakeLists.txt): a fused multiply-add would
// round differently from the scalar lane.
#include "cpu/simd_sampling.hpp"

#include "cpu/simd_x86.hpp"

#if defined(PBVR_SIMD_X86)
// The ISA for this file's functions only (the dispatch calls them on CPUs
// that have it): GCC's pragma, or clang's equivalent.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace pbvr::detail::avx2 {
namespace lane_math = ::pbvr::detail::avx2;

// The order matters, and is not sorted: the lane types,
#include "cpu/lanes_avx2.inl"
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

constexpr int kHalfLanes = kSimdLanes / 2;

/// Which of the 16 slots each lane reads: permutes use the low 3 bits, and
/// `upper` picks the table's second half.
struct SlotIndex {
  __m256i slot;
  __m256 upper;
};

/// Each lane's slot's value of a 16-entry table.
inline F8 perSlot(const SlotIndex& s, __m256 slots0to7, __m256 slots8to15) {
  return select(M8{s.upper}, F8{_mm256_permutevar8x32_ps(slots8to15, s.slot)},
                F8{_mm256_permutevar8x32_ps(slots0to7, s.slot)});
}

inline F8 perSlot(const SlotIndex& s, const float table[kSimdLanes]) {
  return perSlot(s, _mm256_load_ps(table), _mm256_load_ps(table + kHalfLanes));
}

/// The low (or high) 32-bit words of 8 64-bit values, in order.
inline __m256i words(__m256i values0to3, __m256i values4to7, bool high) {
  // Per 128-bit half: words of a0 a1 b0 b1 | a2 a3 b2 b3; then 64-bit pairs reordered.
  const __m256 pairs =
      high ? _mm256_shuffle_ps(_mm256_castsi256_ps(values0to3), _mm256_castsi256_ps(values4to7),
                               _MM_SHUFFLE(3, 1, 3, 1))
           : _mm256_shuffle_ps(_mm256_castsi256_ps(values0to3), _mm256_castsi256_ps(values4to7),
                               _MM_SHUFFLE(2, 0, 2, 0));
  return _mm256_permute4x64_epi64(_mm256_castps_si256(pairs), _MM_SHUFFLE(3, 1, 2, 0));
}

/// The cells of a batch as sampleLanes reads them: each lane's slot's values.
struct SlotCells {
  const CellSlots& cells;
  SlotIndex slot;

  F8 corner(CornerValue value, int k) const { return perSlot(slot, cells.corners(value, k)); }
  /// float(bound), as _mm256_cvtpd_ps rounds it.
  F8 paperBound() const {
    const __m256 bound0to7 = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 4)),
                                             _mm256_cvtpd_ps(_mm256_load_pd(cells.bound)));
    const __m256 bound8to15 = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 12)),
                                              _mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 8)));
    return perSlot(slot, bound0to7, bound8to15);
  }
  U8 cellIdLow() const { return cellIdWords(false); }
  U8 cellIdHigh() const { return cellIdWords(true); }
  /// The bounds of lanes [4 * part, 4 * part + 4).
  D4 bound(int part) const {
    return D4{_mm256_i32gather_pd(cells.bound, quarter(slot.slot, part), 8)};
  }

 private:
  U8 cellIdWords(bool high) const {
    const auto* ids = reinterpret_cast<const __m256i*>(cells.cellId);
    const __m256i lowSlots = words(_mm256_load_si256(ids), _mm256_load_si256(ids + 1), high);
    const __m256i highSlots = words(_mm256_load_si256(ids + 2), _mm256_load_si256(ids + 3), high);
    return bitsOf(perSlot(slot, _mm256_castsi256_ps(lowSlots), _mm256_castsi256_ps(highSlots)));
  }
};

M8 keepCandidates(const SlotCells& cells, const ProjectionView& v, F8 alpha, F8 depth, F8 distance,
                  F8 u, M8 candidates) {
  return keepByParts(cells, v, alpha, depth, distance, u, candidates);
}

/// What one half tells its batch: bit k of the masks is the half's lane k.
struct HalfMasks {
  unsigned emitted, inView;
};

/// Lanes [first, first + 8) of the batch; first is 0 or 8.
template <typename Modes>
HalfMasks sampleHalf(const CellSlots& cells, const CandidateLanes& lanes,
                     const ParticleFrame& frame, int first, LaneResults& out) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i validLanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes.count - first), lane);
  // Lanes past the count read slot 0 and index 0, as the AVX-512 sampler's do.
  const __m256i slotIds = _mm256_maskload_epi32(lanes.slot + first, validLanes);
  const SlotCells slotCells{cells,
                            {slotIds, _mm256_castsi256_ps(_mm256_cmpgt_epi32(
                                          slotIds, _mm256_set1_epi32(kHalfLanes - 1)))}};
  const auto* index = reinterpret_cast<const long long*>(lanes.index + first);
  const __m256i index0 =
      _mm256_maskload_epi64(index, _mm256_cvtepi32_epi64(quarter(validLanes, 0)));
  const __m256i index4 =
      _mm256_maskload_epi64(index + 4, _mm256_cvtepi32_epi64(quarter(validLanes, 1)));
  const SampledLanes<F8> s = lane_math::sampleLanes<F8>(
      slotCells, U8{words(index0, index4, false)}, U8{words(index0, index4, true)},
      M8{_mm256_castsi256_ps(validLanes)}, frame, Modes{});
  const HalfMasks masks{laneBits(s.emitted), laneBits(s.inView)};
  if (masks.inView != 0) storeKeys(s, frame.projection, first, out);
  return masks;
}

}  // namespace

template <ClassificationMode Classification, DensityMode Density>
void sampleWithModes(const CellSlots& cells, const CandidateLanes& lanes,
                     const ParticleFrame& frame, LaneResults& out) {
  using Modes = FixedModes<Classification, Density>;
  HalfMasks masks = sampleHalf<Modes>(cells, lanes, frame, 0, out);
  if (lanes.count > kHalfLanes) {
    const HalfMasks upper = sampleHalf<Modes>(cells, lanes, frame, kHalfLanes, out);
    masks.emitted |= upper.emitted << kHalfLanes;
    masks.inView |= upper.inView << kHalfLanes;
  }
  out.emitted = masks.emitted;
  out.inView = masks.inView;
}

}  // namespace pbvr::detail::avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

namespace pbvr::detail {

BatchSampler avx2BatchSampler(ClassificationMode classification, DensityMode density) {
#if defined(PBVR_SIMD_X86)
  return avx2::batchSampler(classification, density);
#else
  (void)classification;
  (void)density;
  return nullptr;
#endif
}

}  // namespace pbvr::detail
