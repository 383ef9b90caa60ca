// pbvr: batched candidate sampling with AVX2, for CPUs without AVX-512 (see
// simd_sampling.hpp).
//
// The same steps as the AVX-512 sampler in simd_sampling.cpp, each mirroring a
// line of core/particle.hpp in the same order of operations, on the batch's two
// halves of 8 lanes (a second half with no lanes is skipped). Target "avx2"
// only, not "fma", and compiled with -ffp-contract=off (libpbvr/CMakeLists.txt):
// a fused multiply-add would round differently from the scalar code. AVX2 has
// no mask registers: masks are lanes of all ones, selects are blends, and the
// per-slot tables of 16 are two permutes and a blend.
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

namespace pbvr::detail {

#if defined(PBVR_SIMD_X86)
namespace {

#define PBVR_AVX2 __attribute__((target("avx2")))

constexpr int kHalfLanes = kSimdLanes / 2;

/// 32x32 -> 64 multiplies of every lane by `m`: the low and high words.
/// _mm256_mul_epu32 multiplies the even lanes only, so the odd ones are
/// shifted down to be multiplied.
PBVR_AVX2 inline void mulHiLo(__m256i a, __m256i m, __m256i& hi, __m256i& lo) {
  const __m256i even = _mm256_mul_epu32(a, m);  // lanes 0, 2, ...: whole products
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(a, 32), m);
  lo = _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xAA);
  hi = _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA);
}

/// Philox4x32-10 (Random123's philox4x32round and bumpkey) on 8 counters.
PBVR_AVX2 inline void philox8(__m256i c0, __m256i c1, __m256i c2, __m256i c3, std::uint32_t k0,
                              std::uint32_t k1, __m256i out[4]) {
  const __m256i m0 = _mm256_set1_epi32(static_cast<int>(0xD2511F53u));
  const __m256i m1 = _mm256_set1_epi32(static_cast<int>(0xCD9E8D57u));
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k0 += 0x9E3779B9u;
      k1 += 0xBB67AE85u;
    }
    __m256i hi0, lo0, hi1, lo1;
    mulHiLo(c0, m0, hi0, lo0);
    mulHiLo(c2, m1, hi1, lo1);
    const __m256i n0 =
        _mm256_xor_si256(_mm256_xor_si256(hi1, c1), _mm256_set1_epi32(static_cast<int>(k0)));
    const __m256i n2 =
        _mm256_xor_si256(_mm256_xor_si256(hi0, c3), _mm256_set1_epi32(static_cast<int>(k1)));
    c0 = n0;
    c1 = lo1;
    c2 = n2;
    c3 = lo0;
  }
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

/// unitOpenFloat: exact, the integer is below 2^24.
PBVR_AVX2 inline __m256 unitOpen(__m256i word) {
  const __m256i odd = _mm256_or_si256(_mm256_srli_epi32(word, 8), _mm256_set1_epi32(1));
  return _mm256_mul_ps(_mm256_cvtepi32_ps(odd), _mm256_set1_ps(1.0f / 16777216.0f));
}

/// weigh: ((w0 v0 + w1 v1) + w2 v2) + w3 v3.
PBVR_AVX2 inline __m256 weigh8(const __m256 w[4], const __m256 v[4]) {
  __m256 sum = _mm256_add_ps(_mm256_mul_ps(w[0], v[0]), _mm256_mul_ps(w[1], v[1]));
  sum = _mm256_add_ps(sum, _mm256_mul_ps(w[2], v[2]));
  return _mm256_add_ps(sum, _mm256_mul_ps(w[3], v[3]));
}

/// `mask ? b : a`, per lane.
PBVR_AVX2 inline __m256 select(__m256 mask, __m256 b, __m256 a) {
  return _mm256_blendv_ps(a, b, mask);
}

/// Which of the 16 slots each lane reads: permutes use the low 3 bits, and
/// `upper` picks the table's second half.
struct SlotIndex {
  __m256i low3;
  __m256 upper;
};

/// Each lane's slot's value of a 16-entry table.
PBVR_AVX2 inline __m256 perSlot(const SlotIndex& slot, __m256 slots0to7, __m256 slots8to15) {
  return select(slot.upper, _mm256_permutevar8x32_ps(slots8to15, slot.low3),
                _mm256_permutevar8x32_ps(slots0to7, slot.low3));
}

PBVR_AVX2 inline __m256 perSlot(const SlotIndex& slot, const float table[kSimdLanes]) {
  return perSlot(slot, _mm256_load_ps(table), _mm256_load_ps(table + kHalfLanes));
}

/// Each lane's cell's corner values of a per-slot table.
PBVR_AVX2 inline void perLane(const SlotIndex& slot, const float table[4][kSimdLanes],
                              __m256 out[4]) {
  for (int corner = 0; corner < 4; ++corner) out[corner] = perSlot(slot, table[corner]);
}

/// weigh(w, each lane's cell's corners in a per-slot table).
PBVR_AVX2 inline __m256 weighPerLane(const SlotIndex& slot, const __m256 w[4],
                                     const float table[4][kSimdLanes]) {
  __m256 corner[4];
  perLane(slot, table, corner);
  return weigh8(w, corner);
}

/// `v > 0 ? v : 0`, then `v < high ? v : high`: lookupTf's and packRgb8's
/// clamp, NaN to 0.
PBVR_AVX2 inline __m256 clampBelow(__m256 v, __m256 high) {
  const __m256 zero = _mm256_setzero_ps();
  v = select(_mm256_cmp_ps(v, zero, _CMP_GT_OQ), v, zero);
  return select(_mm256_cmp_ps(v, high, _CMP_LT_OQ), v, high);
}

/// lookupTf(tf, scalar).a: the two entries' opacities gathered.
PBVR_AVX2 inline __m256 tfOpacity(const TfView& tf, __m256 scalar) {
  __m256 x =
      _mm256_mul_ps(_mm256_sub_ps(scalar, _mm256_set1_ps(tf.rangeMin)), _mm256_set1_ps(tf.scale));
  x = clampBelow(x, _mm256_set1_ps(static_cast<float>(tf.size - 1)));
  const __m256i entry = _mm256_min_epi32(_mm256_cvttps_epi32(x), _mm256_set1_epi32(tf.size - 2));
  const __m256 fraction = _mm256_sub_ps(x, _mm256_cvtepi32_ps(entry));
  const __m256i alphaSlot = _mm256_add_epi32(_mm256_slli_epi32(entry, 2), _mm256_set1_epi32(3));
  const float* table = &tf.table[0].r;
  const __m256 alphaA = _mm256_i32gather_ps(table, alphaSlot, 4);
  const __m256 alphaB =
      _mm256_i32gather_ps(table, _mm256_add_epi32(alphaSlot, _mm256_set1_epi32(4)), 4);
  return _mm256_add_ps(alphaA, _mm256_mul_ps(fraction, _mm256_sub_ps(alphaB, alphaA)));
}

/// packRgb8's channel: clamped to [0, 1], then v * 255 + 0.5 (a multiply and
/// an add, each rounded) truncated; below 2^31, so the signed conversion is
/// the unsigned one.
PBVR_AVX2 inline __m256i channel8(__m256 v) {
  v = clampBelow(v, _mm256_set1_ps(1.0f));
  return _mm256_cvttps_epi32(
      _mm256_add_ps(_mm256_mul_ps(v, _mm256_set1_ps(255.0f)), _mm256_set1_ps(0.5f)));
}

/// A candidate's opacity, and its key's payload.
struct Shading {
  __m256 alpha;
  __m256i payload;
};

/// Pre-classification: the corners' RGBA interpolated, alpha = weigh(w,
/// opacity) and the payload packRgb8(weigh(w, red), weigh(w, green),
/// weigh(w, blue)). Post (and pixel): the TF's opacity at the interpolated
/// scalar, whose bits are the payload (the colour is looked up when
/// superimposing).
template <int Classification>
PBVR_AVX2 inline Shading shade(const CellSlots& cells, const SlotIndex& slot, const __m256 w[4],
                               const TfView& tf) {
  if constexpr (Classification == kPre) {
    const __m256i red = channel8(weighPerLane(slot, w, cells.color[0]));
    const __m256i green = channel8(weighPerLane(slot, w, cells.color[1]));
    const __m256i blue = channel8(weighPerLane(slot, w, cells.color[2]));
    return {weighPerLane(slot, w, cells.color[3]),
            _mm256_or_si256(_mm256_or_si256(red, _mm256_slli_epi32(green, 8)),
                            _mm256_slli_epi32(blue, 16))};
  } else {
    const __m256 scalar = weighPerLane(slot, w, cells.scalar);
    return {tfOpacity(tf, scalar), _mm256_castps_si256(scalar)};
  }
}

/// The low (or high) 32-bit words of 8 64-bit values, in order.
PBVR_AVX2 inline __m256i words(__m256i values0to3, __m256i values4to7, bool high) {
  // Per 128-bit half: words of a0 a1 b0 b1 | a2 a3 b2 b3; then 64-bit pairs reordered.
  const __m256 pairs =
      high ? _mm256_shuffle_ps(_mm256_castsi256_ps(values0to3), _mm256_castsi256_ps(values4to7),
                               _MM_SHUFFLE(3, 1, 3, 1))
           : _mm256_shuffle_ps(_mm256_castsi256_ps(values0to3), _mm256_castsi256_ps(values4to7),
                               _MM_SHUFFLE(2, 0, 2, 0));
  return _mm256_permute4x64_epi64(_mm256_castps_si256(pairs), _MM_SHUFFLE(3, 1, 2, 0));
}

/// (dx a0 + dy a1) + dz a2, as projectPoint's dot products.
PBVR_AVX2 inline __m256 dot8(__m256 dx, __m256 dy, __m256 dz, const float axis[3]) {
  const __m256 sum = _mm256_add_ps(_mm256_mul_ps(dx, _mm256_set1_ps(axis[0])),
                                   _mm256_mul_ps(dy, _mm256_set1_ps(axis[1])));
  return _mm256_add_ps(sum, _mm256_mul_ps(dz, _mm256_set1_ps(axis[2])));
}

PBVR_AVX2 inline __m128 quarter(__m256 v, int which) {
  return which == 0 ? _mm256_castps256_ps128(v) : _mm256_extractf128_ps(v, 1);
}

PBVR_AVX2 inline __m128i quarter(__m256i v, int which) {
  return which == 0 ? _mm256_castsi256_si128(v) : _mm256_extracti128_si256(v, 1);
}

/// What one half tells its batch: bit k of the masks is the half's lane k.
struct HalfMasks {
  unsigned emitted, inView;
};

/// Lanes [first, first + 8) of the batch; first is 0 or 8. Classification:
/// kPost (also pixel-classification's sampler) or kPre.
template <int Classification, int Density>
PBVR_AVX2 HalfMasks sampleHalf(const CellSlots& cells, const CandidateLanes& lanes,
                               const ParticleFrame& frame, int first, LaneResults& out) {
  const ProjectionView& v = frame.projection;
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i validLanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes.count - first), lane);
  const unsigned valid = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(validLanes)));
  // Lanes past the count read slot 0 and index 0, as the AVX-512 sampler's do.
  const __m256i slotIds = _mm256_maskload_epi32(lanes.slot + first, validLanes);
  const SlotIndex slot{
      slotIds, _mm256_castsi256_ps(_mm256_cmpgt_epi32(slotIds, _mm256_set1_epi32(kHalfLanes - 1)))};
  __m256i r[4];
  {
    // randomWords: counter (cell, index low, index high, purpose ^ cell high).
    const auto* ids = reinterpret_cast<const long long*>(cells.cellId);
    const __m256i id0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(ids));
    const __m256i id4 = _mm256_load_si256(reinterpret_cast<const __m256i*>(ids + 4));
    const __m256i id8 = _mm256_load_si256(reinterpret_cast<const __m256i*>(ids + 8));
    const __m256i id12 = _mm256_load_si256(reinterpret_cast<const __m256i*>(ids + 12));
    const __m256i c0 =
        _mm256_castps_si256(perSlot(slot, _mm256_castsi256_ps(words(id0, id4, false)),
                                    _mm256_castsi256_ps(words(id8, id12, false))));
    const __m256i idHigh =
        _mm256_castps_si256(perSlot(slot, _mm256_castsi256_ps(words(id0, id4, true)),
                                    _mm256_castsi256_ps(words(id8, id12, true))));
    const __m256i c3 = _mm256_xor_si256(
        idHigh, _mm256_set1_epi32(
                    static_cast<int>(static_cast<std::uint32_t>(RandomPurpose::Particle) << 24)));
    const auto* index = reinterpret_cast<const long long*>(lanes.index + first);
    const __m256i index0 =
        _mm256_maskload_epi64(index, _mm256_cvtepi32_epi64(quarter(validLanes, 0)));
    const __m256i index4 =
        _mm256_maskload_epi64(index + 4, _mm256_cvtepi32_epi64(quarter(validLanes, 1)));
    philox8(c0, words(index0, index4, false), words(index0, index4, true), c3,
            static_cast<std::uint32_t>(frame.seed), static_cast<std::uint32_t>(frame.seed >> 32),
            r);
  }
  // glassnerFold.
  __m256 s = unitOpen(r[0]), t = unitOpen(r[1]), u = unitOpen(r[2]);
  const __m256 foldPrism = _mm256_cmp_ps(_mm256_add_ps(s, t), one, _CMP_GT_OQ);
  s = select(foldPrism, _mm256_sub_ps(one, s), s);
  t = select(foldPrism, _mm256_sub_ps(one, t), t);
  const __m256 foldA = _mm256_cmp_ps(_mm256_add_ps(t, u), one, _CMP_GT_OQ);
  const __m256 stu = _mm256_add_ps(_mm256_add_ps(s, t), u);
  const __m256 foldB = _mm256_andnot_ps(foldA, _mm256_cmp_ps(stu, one, _CMP_GT_OQ));
  const __m256 s2 = select(foldB, _mm256_sub_ps(_mm256_sub_ps(one, t), u), s);
  const __m256 t2 = select(foldA, _mm256_sub_ps(one, u), t);
  __m256 u2 = select(foldB, _mm256_sub_ps(stu, one), u);
  u2 = select(foldA, _mm256_sub_ps(_mm256_sub_ps(one, s), t), u2);
  const __m256 w[4] = {_mm256_sub_ps(_mm256_sub_ps(_mm256_sub_ps(one, s2), t2), u2), s2, t2, u2};
  const Shading shading = shade<Classification>(cells, slot, w, frame.tf);
  const __m256 alpha = shading.alpha;

  const __m256 uTest = unitOpen(r[3]);
  const __m256 px = weighPerLane(slot, w, cells.x);
  const __m256 py = weighPerLane(slot, w, cells.y);
  const __m256 pz = weighPerLane(slot, w, cells.z);

  // projectPoint.
  const __m256 dx = _mm256_sub_ps(px, _mm256_set1_ps(v.eye[0]));
  const __m256 dy = _mm256_sub_ps(py, _mm256_set1_ps(v.eye[1]));
  const __m256 dz = _mm256_sub_ps(pz, _mm256_set1_ps(v.eye[2]));
  const __m256 depth = dot8(dx, dy, dz, v.forward);
  __m256 inViewLanes = _mm256_and_ps(_mm256_cmp_ps(depth, _mm256_set1_ps(v.nearPlane), _CMP_GE_OQ),
                                     _mm256_cmp_ps(depth, _mm256_set1_ps(v.farPlane), _CMP_LE_OQ));
  const __m256 xe = dot8(dx, dy, dz, v.right), ye = dot8(dx, dy, dz, v.up);
  const __m256 scale =
      v.orthographic ? _mm256_set1_ps(v.focal) : _mm256_div_ps(_mm256_set1_ps(v.focal), depth);
  const __m256 sx = _mm256_add_ps(_mm256_set1_ps(v.centerX), _mm256_mul_ps(xe, scale));
  const __m256 sy = _mm256_sub_ps(_mm256_set1_ps(v.centerY), _mm256_mul_ps(ye, scale));
  inViewLanes = _mm256_and_ps(inViewLanes, _mm256_cmp_ps(sx, zero, _CMP_GE_OQ));
  inViewLanes = _mm256_and_ps(inViewLanes, _mm256_cmp_ps(sy, zero, _CMP_GE_OQ));
  inViewLanes = _mm256_and_ps(
      inViewLanes, _mm256_cmp_ps(sx, _mm256_set1_ps(static_cast<float>(v.widthSub)), _CMP_LT_OQ));
  inViewLanes = _mm256_and_ps(
      inViewLanes, _mm256_cmp_ps(sy, _mm256_set1_ps(static_cast<float>(v.heightSub)), _CMP_LT_OQ));
  const __m256i ix = _mm256_cvttps_epi32(sx), iy = _mm256_cvttps_epi32(sy);
  inViewLanes = _mm256_and_ps(
      inViewLanes, _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(v.widthSub), ix)));
  inViewLanes = _mm256_and_ps(
      inViewLanes, _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(v.heightSub), iy)));
  unsigned inView = static_cast<unsigned>(_mm256_movemask_ps(inViewLanes));

  unsigned emitted;
  if constexpr (Density == kOpacityDensity) {
    // Projected first; then keepCandidate in double, 4 lanes at a time.
    inView &= valid;
    const __m256 distance = _mm256_sqrt_ps(_mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz)));
    __m256 clamped = select(_mm256_cmp_ps(alpha, zero, _CMP_GT_OQ), alpha, zero);
    clamped = select(_mm256_cmp_ps(alpha, _mm256_set1_ps(kMaxCorrectOpacity), _CMP_LT_OQ), clamped,
                     _mm256_set1_ps(kMaxCorrectOpacity));
    const __m256d oneD = _mm256_set1_pd(1.0);
    unsigned keep = 0;
    for (int q = 0; q < 2; ++q) {
      const unsigned laneMask = (inView >> (4 * q)) & 0xFu;
      if (laneMask == 0) continue;
      const __m256d z = _mm256_cvtps_pd(quarter(depth, q));
      const __m256d weight = v.orthographic ? oneD
                                            : _mm256_div_pd(_mm256_cvtps_pd(quarter(distance, q)),
                                                            _mm256_mul_pd(_mm256_mul_pd(z, z), z));
      const __m256d bound = _mm256_i32gather_pd(cells.bound, quarter(slotIds, q), 8);
      const __m256d threshold = _mm256_mul_pd(_mm256_cvtps_pd(quarter(uTest, q)), bound);
      const __m256d a = _mm256_cvtps_pd(quarter(clamped, q));
      const __m256d aw = _mm256_mul_pd(a, weight);
      const unsigned accept =
          laneMask &
          static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(threshold, aw, _CMP_LT_OQ)));
      const unsigned reject =
          laneMask & static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(
                         _mm256_mul_pd(threshold, _mm256_sub_pd(oneD, a)), aw, _CMP_GE_OQ)));
      unsigned quarterKeep = accept;
      unsigned undecided = laneMask & ~(accept | reject);
      if (undecided != 0) {  // the squeeze did not decide: the logarithm, per lane
        alignas(32) double thresholds[4], weights[4];
        alignas(16) float alphas[4];
        _mm256_store_pd(thresholds, threshold);
        _mm256_store_pd(weights, weight);
        _mm_store_ps(alphas, quarter(alpha, q));
        for (; undecided != 0; undecided &= undecided - 1) {
          const int k = __builtin_ctz(undecided);
          if (thresholds[k] < unitExtinction(alphas[k]) * weights[k]) quarterKeep |= 1u << k;
        }
      }
      keep |= quarterKeep << (4 * q);
    }
    emitted = keep;
    inView = emitted;
  } else {
    // u * a < alpha, then the projection; a = float(bound) as cvtpd_ps rounds it.
    const __m256 bound0to7 = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 4)),
                                             _mm256_cvtpd_ps(_mm256_load_pd(cells.bound)));
    const __m256 bound8to15 = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 12)),
                                              _mm256_cvtpd_ps(_mm256_load_pd(cells.bound + 8)));
    const __m256 bound = perSlot(slot, bound0to7, bound8to15);
    emitted = valid & static_cast<unsigned>(_mm256_movemask_ps(
                          _mm256_cmp_ps(_mm256_mul_ps(uTest, bound), alpha, _CMP_LT_OQ)));
    inView &= emitted;
  }
  if (inView == 0) return {emitted, inView};

  // makeKey(depth, payload) and y * widthSub + x, 4 lanes at a time.
  const __m256i depthBits = _mm256_castps_si256(depth);
  const __m256i payload = shading.payload;
  const __m256i width = _mm256_set1_epi64x(v.widthSub);
  for (int q = 0; q < 2; ++q) {
    const __m256i key =
        _mm256_or_si256(_mm256_slli_epi64(_mm256_cvtepu32_epi64(quarter(depthBits, q)), 32),
                        _mm256_cvtepu32_epi64(quarter(payload, q)));
    const __m256i subpixel =
        _mm256_add_epi64(_mm256_mul_epu32(_mm256_cvtepu32_epi64(quarter(iy, q)), width),
                         _mm256_cvtepu32_epi64(quarter(ix, q)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.key + first + 4 * q), key);
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.subpixel + first + 4 * q), subpixel);
  }
  return {emitted, inView};
}

template <int Classification, int Density>
PBVR_AVX2 void sampleBatch(const CellSlots& cells, const CandidateLanes& lanes,
                           const ParticleFrame& frame, LaneResults& out) {
  HalfMasks masks = sampleHalf<Classification, Density>(cells, lanes, frame, 0, out);
  if (lanes.count > kHalfLanes) {
    const HalfMasks upper =
        sampleHalf<Classification, Density>(cells, lanes, frame, kHalfLanes, out);
    masks.emitted |= upper.emitted << kHalfLanes;
    masks.inView |= upper.inView << kHalfLanes;
  }
  out.emitted = masks.emitted;
  out.inView = masks.inView;
}

}  // namespace
#endif

BatchSampler avx2BatchSampler(int classification, int density) {
#if defined(PBVR_SIMD_X86)
  // [pre-classification][opacity density]; pixel-classification samples as post does.
  static constexpr BatchSampler kSamplers[2][2] = {
      {&sampleBatch<kPost, kPaperDensity>, &sampleBatch<kPost, kOpacityDensity>},
      {&sampleBatch<kPre, kPaperDensity>, &sampleBatch<kPre, kOpacityDensity>}};
  return kSamplers[classification == kPre][density == kOpacityDensity];
#else
  (void)classification;
  (void)density;
  return nullptr;
#endif
}

}  // namespace pbvr::detail
