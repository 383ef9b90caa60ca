// pbvr: AVX-512 lanes for core/particle_math.inl: 16 floats and 32-bit
// integers in __m512 registers, masks in __mmask16, 8 doubles in __m512d,
// with the operations of core/lanes.hpp's scalar lane and the same rounding
// (plain IEEE operations, ordered comparisons that are false on NaN as C++'s
// are; GCC writes _mm512_mul_ps and _mm512_add_ps as vector arithmetic, so the
// file must be compiled with -ffp-contract=off lest they fuse).
//
// No include guard and no #include: included once, inside the AVX-512
// sampler's namespace and target region (cpu/simd_sampling_avx512.cpp), after
// <immintrin.h>.

struct M16 {
  __mmask16 v;
};
struct I16 {
  __m512i v;
  I16() = default;
  I16(std::int32_t x) : v(_mm512_set1_epi32(x)) {}
  explicit I16(__m512i x) : v(x) {}
};
struct U16 {
  __m512i v;
  U16() = default;
  U16(std::uint32_t x) : v(_mm512_set1_epi32(static_cast<int>(x))) {}
  explicit U16(__m512i x) : v(x) {}
};
struct DM8 {
  __mmask8 v;
};
struct D8 {
  __m512d v;
  D8() = default;
  D8(double x) : v(_mm512_set1_pd(x)) {}
  explicit D8(__m512d x) : v(x) {}
};
struct F16 {
  using Mask = M16;
  using Int = I16;
  using Uint = U16;
  using Double = D8;  // the doubles of a half: two parts
  static constexpr int kLanes = 16;
  static constexpr int kParts = 2;
  __m512 v;
  F16() = default;
  F16(float x) : v(_mm512_set1_ps(x)) {}
  explicit F16(__m512 x) : v(x) {}
  /// Lane k set where bit k is.
  static M16 maskFromBits(unsigned bits) { return M16{static_cast<__mmask16>(bits)}; }
};

inline F16 operator+(F16 a, F16 b) {
  return F16{_mm512_add_ps(a.v, b.v)};
}
inline F16 operator-(F16 a, F16 b) {
  return F16{_mm512_sub_ps(a.v, b.v)};
}
inline F16 operator*(F16 a, F16 b) {
  return F16{_mm512_mul_ps(a.v, b.v)};
}
inline F16 operator/(F16 a, F16 b) {
  return F16{_mm512_div_ps(a.v, b.v)};
}
inline M16 operator<(F16 a, F16 b) {
  return M16{_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)};
}
inline M16 operator<=(F16 a, F16 b) {
  return M16{_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)};
}
inline M16 operator>(F16 a, F16 b) {
  return M16{_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)};
}
inline M16 operator>=(F16 a, F16 b) {
  return M16{_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)};
}

inline I16 operator+(I16 a, I16 b) {
  return I16{_mm512_add_epi32(a.v, b.v)};
}
inline M16 operator<(I16 a, I16 b) {
  return M16{_mm512_cmplt_epi32_mask(a.v, b.v)};
}

inline U16 operator^(U16 a, U16 b) {
  return U16{_mm512_xor_si512(a.v, b.v)};
}
inline U16 operator|(U16 a, U16 b) {
  return U16{_mm512_or_si512(a.v, b.v)};
}
inline U16 operator>>(U16 a, int bits) {
  return U16{_mm512_srli_epi32(a.v, static_cast<unsigned>(bits))};
}
inline U16 operator<<(U16 a, int bits) {
  return U16{_mm512_slli_epi32(a.v, static_cast<unsigned>(bits))};
}

inline D8 operator-(D8 a, D8 b) {
  return D8{_mm512_sub_pd(a.v, b.v)};
}
inline D8 operator*(D8 a, D8 b) {
  return D8{_mm512_mul_pd(a.v, b.v)};
}
inline D8 operator/(D8 a, D8 b) {
  return D8{_mm512_div_pd(a.v, b.v)};
}
inline DM8 operator<(D8 a, D8 b) {
  return DM8{_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)};
}
inline DM8 operator>=(D8 a, D8 b) {
  return DM8{_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)};
}

inline M16 maskAnd(M16 a, M16 b) {
  return M16{_mm512_kand(a.v, b.v)};
}
inline M16 maskOr(M16 a, M16 b) {
  return M16{_mm512_kor(a.v, b.v)};
}
inline M16 maskAndNot(M16 a, M16 b) {
  return M16{_mm512_kandn(b.v, a.v)};
}
inline bool anyLane(M16 m) {
  return m.v != 0;
}
/// Bit k of the result is lane k.
inline unsigned laneBits(M16 m) {
  return m.v;
}
inline unsigned laneBits(DM8 m) {
  return m.v;
}

inline F16 select(M16 m, F16 a, F16 b) {
  return F16{_mm512_mask_blend_ps(m.v, b.v, a.v)};
}
inline I16 select(M16 m, I16 a, I16 b) {
  return I16{_mm512_mask_blend_epi32(m.v, b.v, a.v)};
}

inline F16 toFloat(I16 v) {
  return F16{_mm512_cvtepi32_ps(v.v)};
}
inline I16 truncToInt(F16 v) {
  return I16{_mm512_cvttps_epi32(v.v)};
}
inline I16 asSigned(U16 v) {
  return I16{v.v};
}
inline U16 asUnsigned(I16 v) {
  return U16{v.v};
}
inline U16 bitsOf(F16 v) {
  return U16{_mm512_castps_si512(v.v)};
}
inline I16 minLane(I16 a, I16 b) {
  return I16{_mm512_min_epi32(a.v, b.v)};
}
inline F16 sqrtLane(F16 v) {
  return F16{_mm512_sqrt_ps(v.v)};
}

/// 32x32 -> 64 multiplies of every lane by `m`: the high and low words.
inline void mulHiLo(U16 a, std::uint32_t m, U16& hi, U16& lo) {
  const __m512i factor = _mm512_set1_epi32(static_cast<int>(m));
  const __m512i even = _mm512_mul_epu32(a.v, factor);  // lanes 0, 2, ...: whole products
  const __m512i odd = _mm512_mul_epu32(_mm512_srli_epi64(a.v, 32), factor);
  lo = U16{_mm512_mask_blend_epi32(0xAAAA, even, _mm512_slli_epi64(odd, 32))};
  hi = U16{_mm512_mask_blend_epi32(0xAAAA, _mm512_srli_epi64(even, 32), odd)};
}

inline __m256 half(__m512 v, int which) {
  return which == 0 ? _mm512_castps512_ps256(v)
                    : _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
}
inline __m256i half(__m512i v, int which) {
  return which == 0 ? _mm512_castsi512_si256(v) : _mm512_extracti64x4_epi64(v, 1);
}
/// Lanes [8 * which, 8 * which + 8) as doubles.
inline D8 toDouble(F16 v, int which) {
  return D8{_mm512_cvtps_pd(half(v.v, which))};
}

// Aligned stores of every lane.
inline void store(float* out, F16 v) {
  _mm512_store_ps(out, v.v);
}
inline void store(double* out, D8 v) {
  _mm512_store_pd(out, v.v);
}
/// out[k] = high[k] << 32 | low[k].
inline void storeWide(std::uint64_t* out, U16 low, U16 high) {
  for (int h = 0; h < 2; ++h)
    _mm512_store_si512(
        out + 8 * h, _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(half(high.v, h)), 32),
                                     _mm512_cvtepu32_epi64(half(low.v, h))));
}
/// out[k] = row[k] * width + column[k], rows and columns non-negative.
inline void storeRowMajor(std::uint64_t* out, I16 row, int width, I16 column) {
  const __m512i wide = _mm512_set1_epi64(width);
  for (int h = 0; h < 2; ++h)
    _mm512_store_si512(
        out + 8 * h, _mm512_add_epi64(_mm512_mul_epu32(_mm512_cvtepu32_epi64(half(row.v, h)), wide),
                                      _mm512_cvtepu32_epi64(half(column.v, h))));
}

inline F16 gatherLane(const float* table, I16 index, int stride) {
  return F16{_mm512_i32gather_ps(_mm512_mullo_epi32(index.v, _mm512_set1_epi32(stride)), table, 4)};
}
