// pbvr: batched candidate sampling with AVX2, for CPUs without AVX-512 (see
// simd_sampling.hpp): core/particle_math.inl's sampleLanes on 8-float lanes
// (cpu/lanes_avx2.inl), over the batch's two halves (a second half with no
// lanes is skipped). This file holds only what is particular to the ISA: how
// a lane finds its cell's values among the batch's 16 slots (two permutes and
// a blend), the opacity-correct test four doubles at a time, and the 64-bit
// keys. Target "avx2" only, not "fma", and compiled with -ffp-contract=off
// (libpbvr/CMakeLists.txt): a fused multiply-add would round differently from
// the scalar lane.
#include "cpu/simd_sampling.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#define PBVR_SIMD_X86 1
#include <immintrin.h>
// GCC 12 warns inside its own intrinsics, whose _mm256_undefined_* are
// deliberately uninitialised (GCC bug 105593, fixed in GCC 13).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#endif

#if defined(PBVR_SIMD_X86)
#pragma GCC push_options
#pragma GCC target("avx2")
namespace pbvr::detail::avx2 {
namespace lane_math = ::pbvr::detail::avx2;

#include "core/particle_math.inl"
#include "cpu/lanes_avx2.inl"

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

inline __m128 quarter(__m256 v, int which) {
  return which == 0 ? _mm256_castps256_ps128(v) : _mm256_extractf128_ps(v, 1);
}

inline __m128i quarter(__m256i v, int which) {
  return which == 0 ? _mm256_castsi256_si128(v) : _mm256_extracti128_si256(v, 1);
}

inline D4 toDouble(F8 v, int which) {
  return D4{_mm256_cvtps_pd(quarter(v.v, which))};
}

/// The cells of a batch as sampleLanes reads them: each lane's slot's values.
struct SlotCells {
  const CellSlots& cells;
  SlotIndex slot;

  F8 corner(CornerValue value, int k) const {
    switch (value) {
      case kCornerX:
        return perSlot(slot, cells.x[k]);
      case kCornerY:
        return perSlot(slot, cells.y[k]);
      case kCornerZ:
        return perSlot(slot, cells.z[k]);
      case kCornerScalar:
        return perSlot(slot, cells.scalar[k]);
      case kCornerRed:
        return perSlot(slot, cells.color[0][k]);
      case kCornerGreen:
        return perSlot(slot, cells.color[1][k]);
      case kCornerBlue:
        return perSlot(slot, cells.color[2][k]);
      case kCornerAlpha:
        break;
    }
    return perSlot(slot, cells.color[3][k]);
  }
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
  /// The bounds of lanes [4 * which, 4 * which + 4).
  D4 bound(int which) const {
    return D4{_mm256_i32gather_pd(cells.bound, quarter(slot.slot, which), 8)};
  }

 private:
  U8 cellIdWords(bool high) const {
    const auto* ids = reinterpret_cast<const __m256i*>(cells.cellId);
    const __m256i lowSlots = words(_mm256_load_si256(ids), _mm256_load_si256(ids + 1), high);
    const __m256i highSlots = words(_mm256_load_si256(ids + 2), _mm256_load_si256(ids + 3), high);
    return bitsOf(perSlot(slot, _mm256_castsi256_ps(lowSlots), _mm256_castsi256_ps(highSlots)));
  }
};

/// The opacity-correct test of sampleLanes, in double, 4 lanes at a time;
/// the lanes the squeeze leaves undecided take the logarithm one by one.
M8 keepCandidates(const SlotCells& cells, const ProjectionView& v, F8 alpha, F8 depth, F8 distance,
                  F8 u, M8 candidates) {
  const unsigned lanes = laneBits(candidates);
  const F8 clamped = clampOpacity(alpha);
  unsigned keep = 0;
  for (int q = 0; q < 2; ++q) {
    const unsigned laneMask = (lanes >> (4 * q)) & 0xFu;
    if (laneMask == 0) continue;
    const KeepSqueeze<D4> s =
        squeezeCandidates(v.orthographic != 0, cells.bound(q), toDouble(clamped, q),
                          toDouble(depth, q), toDouble(distance, q), toDouble(u, q));
    const unsigned accept = laneMask & laneBits(s.accept);
    unsigned undecided = laneMask & ~(accept | laneBits(s.reject));
    unsigned quarterKeep = accept;
    if (undecided != 0) {
      alignas(32) double thresholds[4], weights[4];
      alignas(16) float alphas[4];
      _mm256_store_pd(thresholds, s.threshold.v);
      _mm256_store_pd(weights, s.weight.v);
      _mm_store_ps(alphas, quarter(alpha.v, q));
      for (; undecided != 0; undecided &= undecided - 1) {
        const int k = __builtin_ctz(undecided);
        if (thresholds[k] < unitExtinction(alphas[k]) * weights[k]) quarterKeep |= 1u << k;
      }
    }
    keep |= quarterKeep << (4 * q);
  }
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256i kept = _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(keep)), bit);
  return M8{_mm256_castsi256_ps(_mm256_cmpeq_epi32(kept, bit))};
}

/// What one half tells its batch: bit k of the masks is the half's lane k.
struct HalfMasks {
  unsigned emitted, inView;
};

/// Lanes [first, first + 8) of the batch; first is 0 or 8.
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
  const SampledLanes<F8> s = lane_math::sampleLanes<F8>(slotCells, U8{words(index0, index4, false)},
                                                        U8{words(index0, index4, true)},
                                                        M8{_mm256_castsi256_ps(validLanes)}, frame);
  const HalfMasks masks{laneBits(s.emitted), laneBits(s.inView)};
  if (masks.inView == 0) return masks;

  // makeKey(depth, payload) and y * widthSub + x, 4 lanes at a time.
  const __m256i depthBits = _mm256_castps_si256(s.depth.v);
  const __m256i width = _mm256_set1_epi64x(frame.projection.widthSub);
  for (int q = 0; q < 2; ++q) {
    const __m256i key =
        _mm256_or_si256(_mm256_slli_epi64(_mm256_cvtepu32_epi64(quarter(depthBits, q)), 32),
                        _mm256_cvtepu32_epi64(quarter(s.payload.v, q)));
    const __m256i subpixel =
        _mm256_add_epi64(_mm256_mul_epu32(_mm256_cvtepu32_epi64(quarter(s.row.v, q)), width),
                         _mm256_cvtepu32_epi64(quarter(s.column.v, q)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.key + first + 4 * q), key);
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.subpixel + first + 4 * q), subpixel);
  }
  return masks;
}

/// Classification: kPost (also pixel-classification's sampler) or kPre.
template <int Classification, int Density>
void sampleBatch(const CellSlots& cells, const CandidateLanes& lanes, const ParticleFrame& anyMode,
                 LaneResults& out) {
  ParticleFrame frame = anyMode;  // constant modes: their branches fold away
  frame.classification = Classification;
  frame.density = Density;
  HalfMasks masks = sampleHalf(cells, lanes, frame, 0, out);
  if (lanes.count > kHalfLanes) {
    const HalfMasks upper = sampleHalf(cells, lanes, frame, kHalfLanes, out);
    masks.emitted |= upper.emitted << kHalfLanes;
    masks.inView |= upper.inView << kHalfLanes;
  }
  out.emitted = masks.emitted;
  out.inView = masks.inView;
}

}  // namespace

BatchSampler batchSampler(int classification, int density) {
  // [pre-classification][opacity density]; pixel-classification samples as post does.
  static constexpr BatchSampler kSamplers[2][2] = {
      {&sampleBatch<kPost, kPaperDensity>, &sampleBatch<kPost, kOpacityDensity>},
      {&sampleBatch<kPre, kPaperDensity>, &sampleBatch<kPre, kOpacityDensity>}};
  return kSamplers[classification == kPre][density == kOpacityDensity];
}

}  // namespace pbvr::detail::avx2
#pragma GCC pop_options
#endif

namespace pbvr::detail {

BatchSampler avx2BatchSampler(int classification, int density) {
#if defined(PBVR_SIMD_X86)
  return avx2::batchSampler(classification, density);
#else
  (void)classification;
  (void)density;
  return nullptr;
#endif
}

}  // namespace pbvr::detail
