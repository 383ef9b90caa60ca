// pbvr: batched candidate sampling with AVX-512 (see simd_sampling.hpp).
//
// Every step below mirrors a line of core/particle.hpp and the functions it
// calls, in the same order of operations; comparisons use the ordered
// predicates, which are false on NaN as C++'s are. Compiled with
// -ffp-contract=off (libpbvr/CMakeLists.txt): GCC writes _mm512_mul_ps and
// _mm512_add_ps as plain vector arithmetic, which it could otherwise fuse.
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

namespace pbvr::detail {

#if defined(PBVR_SIMD_X86)
namespace {

#define PBVR_AVX512 __attribute__((target("avx512f")))

/// 32x32 -> 64 multiplies of every lane by `m`: the low and high words.
PBVR_AVX512 inline void mulHiLo(__m512i a, __m512i m, __m512i& hi, __m512i& lo) {
  const __m512i even = _mm512_mul_epu32(a, m);  // lanes 0, 2, ...: whole products
  const __m512i odd = _mm512_mul_epu32(_mm512_srli_epi64(a, 32), m);
  lo = _mm512_mask_blend_epi32(0xAAAA, even, _mm512_slli_epi64(odd, 32));
  hi = _mm512_mask_blend_epi32(0xAAAA, _mm512_srli_epi64(even, 32), odd);
}

/// Philox4x32-10 (Random123's philox4x32round and bumpkey) on 16 counters.
PBVR_AVX512 inline void philox16(__m512i c0, __m512i c1, __m512i c2, __m512i c3, std::uint32_t k0,
                                 std::uint32_t k1, __m512i out[4]) {
  const __m512i m0 = _mm512_set1_epi32(static_cast<int>(0xD2511F53u));
  const __m512i m1 = _mm512_set1_epi32(static_cast<int>(0xCD9E8D57u));
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k0 += 0x9E3779B9u;
      k1 += 0xBB67AE85u;
    }
    __m512i hi0, lo0, hi1, lo1;
    mulHiLo(c0, m0, hi0, lo0);
    mulHiLo(c2, m1, hi1, lo1);
    // 0x96: a ^ b ^ c.
    const __m512i n0 =
        _mm512_ternarylogic_epi32(hi1, c1, _mm512_set1_epi32(static_cast<int>(k0)), 0x96);
    const __m512i n2 =
        _mm512_ternarylogic_epi32(hi0, c3, _mm512_set1_epi32(static_cast<int>(k1)), 0x96);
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
PBVR_AVX512 inline __m512 unitOpen(__m512i word) {
  const __m512i odd = _mm512_or_si512(_mm512_srli_epi32(word, 8), _mm512_set1_epi32(1));
  return _mm512_mul_ps(_mm512_cvtepi32_ps(odd), _mm512_set1_ps(1.0f / 16777216.0f));
}

/// weigh: ((w0 v0 + w1 v1) + w2 v2) + w3 v3.
PBVR_AVX512 inline __m512 weigh16(const __m512 w[4], const __m512 v[4]) {
  __m512 sum = _mm512_add_ps(_mm512_mul_ps(w[0], v[0]), _mm512_mul_ps(w[1], v[1]));
  sum = _mm512_add_ps(sum, _mm512_mul_ps(w[2], v[2]));
  return _mm512_add_ps(sum, _mm512_mul_ps(w[3], v[3]));
}

/// Each lane's cell's value of a per-slot table.
PBVR_AVX512 inline void perLane(__m512i slot, const float table[4][kSimdLanes], __m512 out[4]) {
  for (int corner = 0; corner < 4; ++corner)
    out[corner] = _mm512_permutexvar_ps(slot, _mm512_load_ps(table[corner]));
}

/// weigh(w, each lane's cell's corners in a per-slot table).
PBVR_AVX512 inline __m512 weighPerLane(__m512i slot, const __m512 w[4],
                                       const float table[4][kSimdLanes]) {
  __m512 corner[4];
  perLane(slot, table, corner);
  return weigh16(w, corner);
}

/// `v > 0 ? v : 0`, then `v < high ? v : high`: lookupTf's and packRgb8's
/// clamp, NaN to 0.
PBVR_AVX512 inline __m512 clampBelow(__m512 v, __m512 high) {
  const __m512 zero = _mm512_setzero_ps();
  v = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(v, zero, _CMP_GT_OQ), zero, v);
  return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(v, high, _CMP_LT_OQ), high, v);
}

/// lookupTf(tf, scalar).a: the two entries' opacities gathered.
PBVR_AVX512 inline __m512 tfOpacity(const TfView& tf, __m512 scalar) {
  __m512 x =
      _mm512_mul_ps(_mm512_sub_ps(scalar, _mm512_set1_ps(tf.rangeMin)), _mm512_set1_ps(tf.scale));
  x = clampBelow(x, _mm512_set1_ps(static_cast<float>(tf.size - 1)));
  const __m512i entry = _mm512_min_epi32(_mm512_cvttps_epi32(x), _mm512_set1_epi32(tf.size - 2));
  const __m512 fraction = _mm512_sub_ps(x, _mm512_cvtepi32_ps(entry));
  const __m512i alphaSlot = _mm512_add_epi32(_mm512_slli_epi32(entry, 2), _mm512_set1_epi32(3));
  const float* table = &tf.table[0].r;
  const __m512 alphaA = _mm512_i32gather_ps(alphaSlot, table, 4);
  const __m512 alphaB =
      _mm512_i32gather_ps(_mm512_add_epi32(alphaSlot, _mm512_set1_epi32(4)), table, 4);
  return _mm512_add_ps(alphaA, _mm512_mul_ps(fraction, _mm512_sub_ps(alphaB, alphaA)));
}

/// packRgb8's channel: clamped to [0, 1], then v * 255 + 0.5 (a multiply and
/// an add, each rounded) truncated; below 2^31, so the signed conversion is
/// the unsigned one.
PBVR_AVX512 inline __m512i channel8(__m512 v) {
  v = clampBelow(v, _mm512_set1_ps(1.0f));
  return _mm512_cvttps_epi32(
      _mm512_add_ps(_mm512_mul_ps(v, _mm512_set1_ps(255.0f)), _mm512_set1_ps(0.5f)));
}

/// A candidate's opacity, and its key's payload.
struct Shading {
  __m512 alpha;
  __m512i payload;
};

/// Pre-classification: the corners' RGBA interpolated, alpha = weigh(w,
/// opacity) and the payload packRgb8(weigh(w, red), weigh(w, green),
/// weigh(w, blue)). Post (and pixel): the TF's opacity at the interpolated
/// scalar, whose bits are the payload (the colour is looked up when
/// superimposing).
template <int Classification>
PBVR_AVX512 inline Shading shade(const CellSlots& cells, __m512i slot, const __m512 w[4],
                                 const TfView& tf) {
  if constexpr (Classification == kPre) {
    const __m512i red = channel8(weighPerLane(slot, w, cells.color[0]));
    const __m512i green = channel8(weighPerLane(slot, w, cells.color[1]));
    const __m512i blue = channel8(weighPerLane(slot, w, cells.color[2]));
    return {weighPerLane(slot, w, cells.color[3]),
            _mm512_or_si512(_mm512_or_si512(red, _mm512_slli_epi32(green, 8)),
                            _mm512_slli_epi32(blue, 16))};
  } else {
    const __m512 scalar = weighPerLane(slot, w, cells.scalar);
    return {tfOpacity(tf, scalar), _mm512_castps_si512(scalar)};
  }
}

/// The low (or high) 32-bit words of 16 64-bit values.
PBVR_AVX512 inline __m512i words(const std::uint64_t* values, __mmask16 lanes, bool high) {
  __m512i a = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(lanes), values);
  __m512i b = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(lanes >> 8), values + 8);
  if (high) {
    a = _mm512_srli_epi64(a, 32);
    b = _mm512_srli_epi64(b, 32);
  }
  return _mm512_inserti64x4(_mm512_castsi256_si512(_mm512_cvtepi64_epi32(a)),
                            _mm512_cvtepi64_epi32(b), 1);
}

/// (dx a0 + dy a1) + dz a2, as projectPoint's dot products.
PBVR_AVX512 inline __m512 dot16(__m512 dx, __m512 dy, __m512 dz, const float axis[3]) {
  const __m512 sum = _mm512_add_ps(_mm512_mul_ps(dx, _mm512_set1_ps(axis[0])),
                                   _mm512_mul_ps(dy, _mm512_set1_ps(axis[1])));
  return _mm512_add_ps(sum, _mm512_mul_ps(dz, _mm512_set1_ps(axis[2])));
}

PBVR_AVX512 inline __m256 half(__m512 v, int which) {
  return which == 0 ? _mm512_castps512_ps256(v)
                    : _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
}

PBVR_AVX512 inline __m256i half(__m512i v, int which) {
  return which == 0 ? _mm512_castsi512_si256(v) : _mm512_extracti64x4_epi64(v, 1);
}

/// Classification: kPost (also pixel-classification's sampler) or kPre.
template <int Classification, int Density>
PBVR_AVX512 void sampleBatch(const CellSlots& cells, const CandidateLanes& lanes,
                             const ParticleFrame& frame, LaneResults& out) {
  const ProjectionView& v = frame.projection;
  const __m512 one = _mm512_set1_ps(1.0f), zero = _mm512_setzero_ps();
  const __mmask16 valid = static_cast<__mmask16>((1u << lanes.count) - 1u);
  const __m512i slot = _mm512_maskz_loadu_epi32(valid, lanes.slot);
  __m512i r[4];
  {
    // randomWords: counter (cell, index low, index high, purpose ^ cell high).
    const __mmask16 allSlots = static_cast<__mmask16>((1u << cells.count) - 1u);
    const __m512i c0 = _mm512_permutexvar_epi32(slot, words(cells.cellId, allSlots, false));
    const __m512i c3 = _mm512_xor_si512(
        _mm512_permutexvar_epi32(slot, words(cells.cellId, allSlots, true)),
        _mm512_set1_epi32(
            static_cast<int>(static_cast<std::uint32_t>(RandomPurpose::Particle) << 24)));
    philox16(c0, words(lanes.index, valid, false), words(lanes.index, valid, true), c3,
             static_cast<std::uint32_t>(frame.seed), static_cast<std::uint32_t>(frame.seed >> 32),
             r);
  }
  // glassnerFold.
  __m512 s = unitOpen(r[0]), t = unitOpen(r[1]), u = unitOpen(r[2]);
  const __mmask16 foldPrism = _mm512_cmp_ps_mask(_mm512_add_ps(s, t), one, _CMP_GT_OQ);
  s = _mm512_mask_sub_ps(s, foldPrism, one, s);
  t = _mm512_mask_sub_ps(t, foldPrism, one, t);
  const __mmask16 foldA = _mm512_cmp_ps_mask(_mm512_add_ps(t, u), one, _CMP_GT_OQ);
  const __m512 stu = _mm512_add_ps(_mm512_add_ps(s, t), u);
  const __mmask16 foldB = _mm512_kandn(foldA, _mm512_cmp_ps_mask(stu, one, _CMP_GT_OQ));
  const __m512 s2 = _mm512_mask_sub_ps(s, foldB, _mm512_sub_ps(one, t), u);
  const __m512 t2 = _mm512_mask_sub_ps(t, foldA, one, u);
  __m512 u2 = _mm512_mask_sub_ps(u, foldB, stu, one);
  u2 = _mm512_mask_sub_ps(u2, foldA, _mm512_sub_ps(one, s), t);
  const __m512 w[4] = {_mm512_sub_ps(_mm512_sub_ps(_mm512_sub_ps(one, s2), t2), u2), s2, t2, u2};
  const Shading shading = shade<Classification>(cells, slot, w, frame.tf);
  const __m512 alpha = shading.alpha;

  const __m512 uTest = unitOpen(r[3]);
  const __m512 px = weighPerLane(slot, w, cells.x);
  const __m512 py = weighPerLane(slot, w, cells.y);
  const __m512 pz = weighPerLane(slot, w, cells.z);

  // projectPoint.
  const __m512 dx = _mm512_sub_ps(px, _mm512_set1_ps(v.eye[0]));
  const __m512 dy = _mm512_sub_ps(py, _mm512_set1_ps(v.eye[1]));
  const __m512 dz = _mm512_sub_ps(pz, _mm512_set1_ps(v.eye[2]));
  const __m512 depth = dot16(dx, dy, dz, v.forward);
  __mmask16 inView = _mm512_kand(_mm512_cmp_ps_mask(depth, _mm512_set1_ps(v.nearPlane), _CMP_GE_OQ),
                                 _mm512_cmp_ps_mask(depth, _mm512_set1_ps(v.farPlane), _CMP_LE_OQ));
  const __m512 xe = dot16(dx, dy, dz, v.right), ye = dot16(dx, dy, dz, v.up);
  const __m512 scale =
      v.orthographic ? _mm512_set1_ps(v.focal) : _mm512_div_ps(_mm512_set1_ps(v.focal), depth);
  const __m512 sx = _mm512_add_ps(_mm512_set1_ps(v.centerX), _mm512_mul_ps(xe, scale));
  const __m512 sy = _mm512_sub_ps(_mm512_set1_ps(v.centerY), _mm512_mul_ps(ye, scale));
  inView = _mm512_kand(inView, _mm512_cmp_ps_mask(sx, zero, _CMP_GE_OQ));
  inView = _mm512_kand(inView, _mm512_cmp_ps_mask(sy, zero, _CMP_GE_OQ));
  inView = _mm512_kand(
      inView, _mm512_cmp_ps_mask(sx, _mm512_set1_ps(static_cast<float>(v.widthSub)), _CMP_LT_OQ));
  inView = _mm512_kand(
      inView, _mm512_cmp_ps_mask(sy, _mm512_set1_ps(static_cast<float>(v.heightSub)), _CMP_LT_OQ));
  const __m512i ix = _mm512_cvttps_epi32(sx), iy = _mm512_cvttps_epi32(sy);
  inView = _mm512_kand(inView, _mm512_cmplt_epi32_mask(ix, _mm512_set1_epi32(v.widthSub)));
  inView = _mm512_kand(inView, _mm512_cmplt_epi32_mask(iy, _mm512_set1_epi32(v.heightSub)));

  __mmask16 emitted;
  if constexpr (Density == kOpacityDensity) {
    // Projected first; then keepCandidate in double, 8 lanes at a time.
    inView = _mm512_kand(inView, valid);
    const __m512 distance = _mm512_sqrt_ps(_mm512_add_ps(
        _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz)));
    __m512 clamped = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(alpha, zero, _CMP_GT_OQ), zero, alpha);
    clamped = _mm512_mask_blend_ps(
        _mm512_cmp_ps_mask(alpha, _mm512_set1_ps(kMaxCorrectOpacity), _CMP_LT_OQ),
        _mm512_set1_ps(kMaxCorrectOpacity), clamped);
    const __m512d boundLow = _mm512_load_pd(cells.bound),
                  boundHigh = _mm512_load_pd(cells.bound + 8);
    const __m512d oneD = _mm512_set1_pd(1.0);
    unsigned keep = 0;
    for (int h = 0; h < 2; ++h) {
      const __mmask8 laneMask = static_cast<__mmask8>(inView >> (8 * h));
      if (laneMask == 0) continue;
      const __m512d z = _mm512_cvtps_pd(half(depth, h));
      const __m512d weight = v.orthographic ? oneD
                                            : _mm512_div_pd(_mm512_cvtps_pd(half(distance, h)),
                                                            _mm512_mul_pd(_mm512_mul_pd(z, z), z));
      const __m512d bound =
          _mm512_permutex2var_pd(boundLow, _mm512_cvtepi32_epi64(half(slot, h)), boundHigh);
      const __m512d threshold = _mm512_mul_pd(_mm512_cvtps_pd(half(uTest, h)), bound);
      const __m512d a = _mm512_cvtps_pd(half(clamped, h));
      const __m512d aw = _mm512_mul_pd(a, weight);
      const __mmask8 accept = _mm512_mask_cmp_pd_mask(laneMask, threshold, aw, _CMP_LT_OQ);
      const __mmask8 reject = _mm512_mask_cmp_pd_mask(
          laneMask, _mm512_mul_pd(threshold, _mm512_sub_pd(oneD, a)), aw, _CMP_GE_OQ);
      unsigned halfKeep = accept;
      unsigned undecided = laneMask & ~(accept | reject) & 0xFFu;
      if (undecided != 0) {  // the squeeze did not decide: the logarithm, per lane
        alignas(64) double thresholds[8], weights[8];
        alignas(32) float alphas[8];
        _mm512_store_pd(thresholds, threshold);
        _mm512_store_pd(weights, weight);
        _mm256_store_ps(alphas, half(alpha, h));
        for (; undecided != 0; undecided &= undecided - 1) {
          const int lane = __builtin_ctz(undecided);
          if (thresholds[lane] < unitExtinction(alphas[lane]) * weights[lane])
            halfKeep |= 1u << lane;
        }
      }
      keep |= halfKeep << (8 * h);
    }
    emitted = static_cast<__mmask16>(keep);
    inView = emitted;
  } else {
    // u * a < alpha, then the projection; a = float(bound) as cvtpd_ps rounds it.
    const __m512 boundTable = _mm512_castpd_ps(_mm512_insertf64x4(
        _mm512_castps_pd(_mm512_castps256_ps512(_mm512_cvtpd_ps(_mm512_load_pd(cells.bound)))),
        _mm256_castps_pd(_mm512_cvtpd_ps(_mm512_load_pd(cells.bound + 8))), 1));
    const __m512 bound = _mm512_permutexvar_ps(slot, boundTable);
    emitted =
        _mm512_kand(valid, _mm512_cmp_ps_mask(_mm512_mul_ps(uTest, bound), alpha, _CMP_LT_OQ));
    inView = _mm512_kand(inView, emitted);
  }
  out.emitted = emitted;
  out.inView = inView;
  if (inView == 0) return;

  // makeKey(depth, payload) and y * widthSub + x, 8 lanes at a time.
  const __m512i depthBits = _mm512_castps_si512(depth);
  const __m512i payload = shading.payload;
  const __m512i width = _mm512_set1_epi64(v.widthSub);
  for (int h = 0; h < 2; ++h) {
    const __m512i key =
        _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(half(depthBits, h)), 32),
                        _mm512_cvtepu32_epi64(half(payload, h)));
    const __m512i subpixel =
        _mm512_add_epi64(_mm512_mul_epu32(_mm512_cvtepu32_epi64(half(iy, h)), width),
                         _mm512_cvtepu32_epi64(half(ix, h)));
    _mm512_store_si512(out.key + 8 * h, key);
    _mm512_store_si512(out.subpixel + 8 * h, subpixel);
  }
}

}  // namespace
#endif

BatchSampler avx512BatchSampler(int classification, int density) {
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
