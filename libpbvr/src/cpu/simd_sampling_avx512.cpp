// pbvr: batched candidate sampling with AVX-512 (see simd_sampling.hpp):
// core/particle_math.inl's sampleLanes on 16-float lanes
// (cpu/lanes_avx512.inl). This file holds only what is particular to the
// ISA: how a lane finds its cell's values among the batch's 16 slots (one
// permute), the opacity-correct test eight doubles at a time, and the 64-bit
// keys. Compiled with -ffp-contract=off (libpbvr/CMakeLists.txt): a fused
// multiply-add would round differently from the scalar lane.
#include "cpu/simd_sampling.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#define PBVR_SIMD_X86 1
#include <immintrin.h>
// GCC 12 warns inside its own intrinsics, whose _mm512_undefined_* are
// deliberately uninitialised (GCC bug 105593, fixed in GCC 13).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#endif

#if defined(PBVR_SIMD_X86)
#pragma GCC push_options
#pragma GCC target("avx512f")
namespace pbvr::detail::avx512 {
namespace lane_math = ::pbvr::detail::avx512;

#include "core/particle_math.inl"
#include "cpu/lanes_avx512.inl"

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

inline __m256 half(__m512 v, int which) {
  return which == 0 ? _mm512_castps512_ps256(v)
                    : _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
}

inline __m256i half(__m512i v, int which) {
  return which == 0 ? _mm512_castsi512_si256(v) : _mm512_extracti64x4_epi64(v, 1);
}

inline D8 toDouble(F16 v, int which) {
  return D8{_mm512_cvtps_pd(half(v.v, which))};
}

/// The cells of a batch as sampleLanes reads them: each lane's slot's values.
struct SlotCells {
  const CellSlots& cells;
  __m512i slot;

  F16 corner(CornerValue value, int k) const {
    switch (value) {
      case kCornerX:
        return perSlot(cells.x[k]);
      case kCornerY:
        return perSlot(cells.y[k]);
      case kCornerZ:
        return perSlot(cells.z[k]);
      case kCornerScalar:
        return perSlot(cells.scalar[k]);
      case kCornerRed:
        return perSlot(cells.color[0][k]);
      case kCornerGreen:
        return perSlot(cells.color[1][k]);
      case kCornerBlue:
        return perSlot(cells.color[2][k]);
      case kCornerAlpha:
        break;
    }
    return perSlot(cells.color[3][k]);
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
  /// The bounds of lanes [8 * which, 8 * which + 8).
  D8 bound(int which) const {
    return D8{_mm512_permutex2var_pd(_mm512_load_pd(cells.bound),
                                     _mm512_cvtepi32_epi64(half(slot, which)),
                                     _mm512_load_pd(cells.bound + 8))};
  }

 private:
  F16 perSlot(const float table[kSimdLanes]) const {
    return F16{_mm512_permutexvar_ps(slot, _mm512_load_ps(table))};
  }
  U16 cellIdWords(bool high) const {
    const __mmask16 allSlots = static_cast<__mmask16>((1u << cells.count) - 1u);
    return U16{_mm512_permutexvar_epi32(slot, words(cells.cellId, allSlots, high))};
  }
};

/// The opacity-correct test of sampleLanes, in double, 8 lanes at a time;
/// the lanes the squeeze leaves undecided take the logarithm one by one.
M16 keepCandidates(const SlotCells& cells, const ProjectionView& v, F16 alpha, F16 depth,
                   F16 distance, F16 u, M16 candidates) {
  const F16 clamped = clampOpacity(alpha);
  unsigned keep = 0;
  for (int h = 0; h < 2; ++h) {
    const unsigned laneMask = (laneBits(candidates) >> (8 * h)) & 0xFFu;
    if (laneMask == 0) continue;
    const KeepSqueeze<D8> s =
        squeezeCandidates(v.orthographic != 0, cells.bound(h), toDouble(clamped, h),
                          toDouble(depth, h), toDouble(distance, h), toDouble(u, h));
    const unsigned accept = laneMask & laneBits(s.accept);
    unsigned undecided = laneMask & ~(accept | laneBits(s.reject));
    unsigned halfKeep = accept;
    if (undecided != 0) {
      alignas(64) double thresholds[8], weights[8];
      alignas(32) float alphas[8];
      _mm512_store_pd(thresholds, s.threshold.v);
      _mm512_store_pd(weights, s.weight.v);
      _mm256_store_ps(alphas, half(alpha.v, h));
      for (; undecided != 0; undecided &= undecided - 1) {
        const int lane = __builtin_ctz(undecided);
        if (thresholds[lane] < unitExtinction(alphas[lane]) * weights[lane]) halfKeep |= 1u << lane;
      }
    }
    keep |= halfKeep << (8 * h);
  }
  return M16{static_cast<__mmask16>(keep)};
}

/// Classification: kPost (also pixel-classification's sampler) or kPre.
template <int Classification, int Density>
void sampleBatch(const CellSlots& cells, const CandidateLanes& lanes, const ParticleFrame& anyMode,
                 LaneResults& out) {
  ParticleFrame frame = anyMode;  // constant modes: their branches fold away
  frame.classification = Classification;
  frame.density = Density;
  const __mmask16 valid = static_cast<__mmask16>((1u << lanes.count) - 1u);
  const SlotCells slotCells{cells, _mm512_maskz_loadu_epi32(valid, lanes.slot)};
  const SampledLanes<F16> s =
      lane_math::sampleLanes<F16>(slotCells, U16{words(lanes.index, valid, false)},
                                  U16{words(lanes.index, valid, true)}, M16{valid}, frame);
  out.emitted = laneBits(s.emitted);
  out.inView = laneBits(s.inView);
  if (out.inView == 0) return;

  // makeKey(depth, payload) and y * widthSub + x, 8 lanes at a time.
  const __m512i depthBits = _mm512_castps_si512(s.depth.v);
  const __m512i width = _mm512_set1_epi64(frame.projection.widthSub);
  for (int h = 0; h < 2; ++h) {
    const __m512i key =
        _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(half(depthBits, h)), 32),
                        _mm512_cvtepu32_epi64(half(s.payload.v, h)));
    const __m512i subpixel =
        _mm512_add_epi64(_mm512_mul_epu32(_mm512_cvtepu32_epi64(half(s.row.v, h)), width),
                         _mm512_cvtepu32_epi64(half(s.column.v, h)));
    _mm512_store_si512(out.key + 8 * h, key);
    _mm512_store_si512(out.subpixel + 8 * h, subpixel);
  }
}

}  // namespace

BatchSampler batchSampler(int classification, int density) {
  // [pre-classification][opacity density]; pixel-classification samples as post does.
  static constexpr BatchSampler kSamplers[2][2] = {
      {&sampleBatch<kPost, kPaperDensity>, &sampleBatch<kPost, kOpacityDensity>},
      {&sampleBatch<kPre, kPaperDensity>, &sampleBatch<kPre, kOpacityDensity>}};
  return kSamplers[classification == kPre][density == kOpacityDensity];
}

}  // namespace pbvr::detail::avx512
#pragma GCC pop_options
#endif

namespace pbvr::detail {

BatchSampler avx512BatchSampler(int classification, int density) {
#if defined(PBVR_SIMD_X86)
  return avx512::batchSampler(classification, density);
#else
  (void)classification;
  (void)density;
  return nullptr;
#endif
}

}  // namespace pbvr::detail
