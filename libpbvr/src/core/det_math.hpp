// pbvr: log and exp from + - * / only.
//
// The opacity-correct mode needs ln() per particle and exp() per cell. The
// host's libm and CUDA's math library may differ in the last bit, which would
// let the two backends keep different particles; these versions use only
// correctly rounded operations (nvcc runs with --fmad=false), so both
// backends compute the same bits. Accuracy: a few ulp over the whole range.
#pragma once

#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"

namespace pbvr::detail {

inline constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, upper 32 bits
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi

inline constexpr std::uint64_t kPositiveInfinityBits = 0x7ff0000000000000ull;
inline constexpr std::uint64_t kNegativeInfinityBits = 0xfff0000000000000ull;
inline constexpr std::uint64_t kNanBits = 0x7ff8000000000000ull;

/// ln(x) for x > 0 and finite; -inf for x == 0; NaN otherwise.
PBVR_HD inline double detLog(double x) {
  if (!(x > 0.0)) return bitsToDouble(x == 0.0 ? kNegativeInfinityBits : kNanBits);
  if (x > 1.7976931348623157e308) return x;  // +inf
  std::uint64_t bits = doubleBits(x);
  int exponent = static_cast<int>((bits >> 52) & 0x7ff);
  if (exponent == 0) {                           // subnormal: scale into the normal range first
    bits = doubleBits(x * 18014398509481984.0);  // 2^54
    exponent = static_cast<int>((bits >> 52) & 0x7ff) - 54;
  }
  exponent -= 1022;  // x = m * 2^exponent with m in [0.5, 1)
  double m = bitsToDouble((bits & 0x000fffffffffffffull) | 0x3fe0000000000000ull);
  if (m < 0.70710678118654752440) {  // m in [sqrt(1/2), sqrt(2))
    m *= 2.0;
    --exponent;
  }
  // ln m = 2 atanh(w), w = (m - 1) / (m + 1), |w| <= 0.1716: the odd series to
  // w^25 leaves an error below 1e-21.
  const double w = (m - 1.0) / (m + 1.0);
  const double w2 = w * w;
  double series = 1.0 / 25.0;
  for (int k = 23; k >= 1; k -= 2) series = 1.0 / k + w2 * series;
  const double e = static_cast<double>(exponent);
  return e * kLn2Hi + (2.0 * w * series + e * kLn2Lo);
}

/// e^x; 0 below -745, +inf above 709.78.
PBVR_HD inline double detExp(double x) {
  if (x != x) return x;
  if (x < -745.0) return 0.0;
  if (x > 709.78) return bitsToDouble(kPositiveInfinityBits);
  // x = k ln2 + r, |r| <= ln2 / 2; e^r by its Taylor series to r^14 (error
  // below 1e-18), then times 2^k in two steps so subnormal results work.
  const double kd = x * 1.44269504088896340736 + (x < 0.0 ? -0.5 : 0.5);
  const int k = static_cast<int>(kd);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double series = 1.0;
  for (int n = 14; n >= 1; --n) series = 1.0 + series * r / n;
  const int half = k / 2;
  const double scaleA = bitsToDouble(static_cast<std::uint64_t>(half + 1023) << 52);
  const double scaleB = bitsToDouble(static_cast<std::uint64_t>(k - half + 1023) << 52);
  return series * scaleA * scaleB;
}

}  // namespace pbvr::detail
