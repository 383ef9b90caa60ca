// pbvr: AVX2 lanes for core/particle_math.inl: 8 floats, 32-bit integers and
// masks in __m256 registers, 4 doubles in __m256d, with the operations of
// core/lanes.hpp's scalar lane and the same rounding (plain IEEE operations,
// ordered comparisons that are false on NaN as C++'s are; GCC writes
// _mm256_mul_ps and _mm256_add_ps as vector arithmetic, so the file must be
// compiled with -ffp-contract=off lest they fuse). AVX2 has no mask registers:
// masks are lanes of all ones.
//
// No include guard and no #include: included once, inside the AVX2 sampler's
// namespace and target region (cpu/simd_sampling_avx2.cpp), after <immintrin.h>.

struct M8 {
  __m256 v;
};
struct I8 {
  __m256i v;
  I8() = default;
  I8(std::int32_t x) : v(_mm256_set1_epi32(x)) {}
  explicit I8(__m256i x) : v(x) {}
};
struct U8 {
  __m256i v;
  U8() = default;
  U8(std::uint32_t x) : v(_mm256_set1_epi32(static_cast<int>(x))) {}
  explicit U8(__m256i x) : v(x) {}
};
struct DM4 {
  __m256d v;
};
struct D4 {
  __m256d v;
  D4() = default;
  D4(double x) : v(_mm256_set1_pd(x)) {}
  explicit D4(__m256d x) : v(x) {}
};
struct F8 {
  using Mask = M8;
  using Int = I8;
  using Uint = U8;
  using Double = D4;  // the doubles of a quarter: two parts
  static constexpr int kLanes = 8;
  static constexpr int kParts = 2;
  __m256 v;
  F8() = default;
  F8(float x) : v(_mm256_set1_ps(x)) {}
  explicit F8(__m256 x) : v(x) {}
  /// Lane k set where bit k is.
  static M8 maskFromBits(unsigned bits) {
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    const __m256i set = _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits)), bit);
    return M8{_mm256_castsi256_ps(_mm256_cmpeq_epi32(set, bit))};
  }
};

inline F8 operator+(F8 a, F8 b) {
  return F8{_mm256_add_ps(a.v, b.v)};
}
inline F8 operator-(F8 a, F8 b) {
  return F8{_mm256_sub_ps(a.v, b.v)};
}
inline F8 operator*(F8 a, F8 b) {
  return F8{_mm256_mul_ps(a.v, b.v)};
}
inline F8 operator/(F8 a, F8 b) {
  return F8{_mm256_div_ps(a.v, b.v)};
}
inline M8 operator<(F8 a, F8 b) {
  return M8{_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)};
}
inline M8 operator<=(F8 a, F8 b) {
  return M8{_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)};
}
inline M8 operator>(F8 a, F8 b) {
  return M8{_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)};
}
inline M8 operator>=(F8 a, F8 b) {
  return M8{_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)};
}

inline I8 operator+(I8 a, I8 b) {
  return I8{_mm256_add_epi32(a.v, b.v)};
}
inline M8 operator<(I8 a, I8 b) {
  return M8{_mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v))};
}

inline U8 operator^(U8 a, U8 b) {
  return U8{_mm256_xor_si256(a.v, b.v)};
}
inline U8 operator|(U8 a, U8 b) {
  return U8{_mm256_or_si256(a.v, b.v)};
}
inline U8 operator>>(U8 a, int bits) {
  return U8{_mm256_srli_epi32(a.v, bits)};
}
inline U8 operator<<(U8 a, int bits) {
  return U8{_mm256_slli_epi32(a.v, bits)};
}

inline D4 operator-(D4 a, D4 b) {
  return D4{_mm256_sub_pd(a.v, b.v)};
}
inline D4 operator*(D4 a, D4 b) {
  return D4{_mm256_mul_pd(a.v, b.v)};
}
inline D4 operator/(D4 a, D4 b) {
  return D4{_mm256_div_pd(a.v, b.v)};
}
inline DM4 operator<(D4 a, D4 b) {
  return DM4{_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)};
}
inline DM4 operator>=(D4 a, D4 b) {
  return DM4{_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)};
}

inline M8 maskAnd(M8 a, M8 b) {
  return M8{_mm256_and_ps(a.v, b.v)};
}
inline M8 maskOr(M8 a, M8 b) {
  return M8{_mm256_or_ps(a.v, b.v)};
}
inline M8 maskAndNot(M8 a, M8 b) {
  return M8{_mm256_andnot_ps(b.v, a.v)};
}
inline bool anyLane(M8 m) {
  return _mm256_movemask_ps(m.v) != 0;
}
/// Bit k of the result is lane k.
inline unsigned laneBits(M8 m) {
  return static_cast<unsigned>(_mm256_movemask_ps(m.v));
}
inline unsigned laneBits(DM4 m) {
  return static_cast<unsigned>(_mm256_movemask_pd(m.v));
}

inline F8 select(M8 m, F8 a, F8 b) {
  return F8{_mm256_blendv_ps(b.v, a.v, m.v)};
}
inline I8 select(M8 m, I8 a, I8 b) {
  return I8{_mm256_castps_si256(
      _mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v))};
}

inline F8 toFloat(I8 v) {
  return F8{_mm256_cvtepi32_ps(v.v)};
}
inline I8 truncToInt(F8 v) {
  return I8{_mm256_cvttps_epi32(v.v)};
}
inline I8 asSigned(U8 v) {
  return I8{v.v};
}
inline U8 asUnsigned(I8 v) {
  return U8{v.v};
}
inline U8 bitsOf(F8 v) {
  return U8{_mm256_castps_si256(v.v)};
}
inline I8 minLane(I8 a, I8 b) {
  return I8{_mm256_min_epi32(a.v, b.v)};
}
inline F8 sqrtLane(F8 v) {
  return F8{_mm256_sqrt_ps(v.v)};
}

/// 32x32 -> 64 multiplies of every lane by `m`: the high and low words.
/// _mm256_mul_epu32 multiplies the even lanes only, so the odd ones are
/// shifted down to be multiplied.
inline void mulHiLo(U8 a, std::uint32_t m, U8& hi, U8& lo) {
  const __m256i factor = _mm256_set1_epi32(static_cast<int>(m));
  const __m256i even = _mm256_mul_epu32(a.v, factor);  // lanes 0, 2, ...: whole products
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(a.v, 32), factor);
  lo = U8{_mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xAA)};
  hi = U8{_mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA)};
}

inline __m128 quarter(__m256 v, int which) {
  return which == 0 ? _mm256_castps256_ps128(v) : _mm256_extractf128_ps(v, 1);
}
inline __m128i quarter(__m256i v, int which) {
  return which == 0 ? _mm256_castsi256_si128(v) : _mm256_extracti128_si256(v, 1);
}
/// Lanes [4 * which, 4 * which + 4) as doubles.
inline D4 toDouble(F8 v, int which) {
  return D4{_mm256_cvtps_pd(quarter(v.v, which))};
}

// Aligned stores of every lane.
inline void store(float* out, F8 v) {
  _mm256_store_ps(out, v.v);
}
inline void store(double* out, D4 v) {
  _mm256_store_pd(out, v.v);
}
/// out[k] = high[k] << 32 | low[k].
inline void storeWide(std::uint64_t* out, U8 low, U8 high) {
  for (int q = 0; q < 2; ++q)
    _mm256_store_si256(
        reinterpret_cast<__m256i*>(out + 4 * q),
        _mm256_or_si256(_mm256_slli_epi64(_mm256_cvtepu32_epi64(quarter(high.v, q)), 32),
                        _mm256_cvtepu32_epi64(quarter(low.v, q))));
}
/// out[k] = row[k] * width + column[k], rows and columns non-negative.
inline void storeRowMajor(std::uint64_t* out, I8 row, int width, I8 column) {
  const __m256i wide = _mm256_set1_epi64x(width);
  for (int q = 0; q < 2; ++q)
    _mm256_store_si256(
        reinterpret_cast<__m256i*>(out + 4 * q),
        _mm256_add_epi64(_mm256_mul_epu32(_mm256_cvtepu32_epi64(quarter(row.v, q)), wide),
                         _mm256_cvtepu32_epi64(quarter(column.v, q))));
}

inline F8 gatherLane(const float* table, I8 index, int stride) {
  return F8{_mm256_i32gather_ps(table, _mm256_mullo_epi32(index.v, _mm256_set1_epi32(stride)), 4)};
}
