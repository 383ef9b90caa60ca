// pbvr: the scalar lane, for the per-particle math of core/particle_math.inl.
//
// The per-particle math is written once, as templates over a lane type F: a
// float for the CUDA kernels and the CPU's scalar loop (one candidate per
// thread or per call), a SIMD register of floats for the CPU's batched
// samplers (cpu/lanes_avx2.hpp, cpu/lanes_avx512.hpp: 8 or 16 candidates per
// call). Everything the templates do to a lane is an operator or one of the
// functions below; a SIMD lane type defines the same functions for its
// registers, with the same rounding (IEEE single operations, no fused
// multiply-adds, comparisons that are false on NaN), so every lane of a batch
// is bit-identical to the scalar candidate.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"

namespace pbvr::detail {

/// The companion types of a float lane type F: its comparison results (Mask)
/// and its signed and unsigned 32-bit integers (Int, Uint). A SIMD lane type
/// names them as members; the scalar lane specialises below. (Doubles, which
/// only the opacity-correct test uses, are lanes of their own, of half the
/// width in SIMD: the samplers split the float lanes for them.)
template <typename F>
struct LaneTypes {
  using Mask = typename F::Mask;
  using Int = typename F::Int;
  using Uint = typename F::Uint;
};

template <>
struct LaneTypes<float> {
  using Mask = bool;
  using Int = std::int32_t;
  using Uint = std::uint32_t;
};

// --- masks ---
PBVR_HD inline bool maskAnd(bool a, bool b) {
  return a && b;
}
PBVR_HD inline bool maskOr(bool a, bool b) {
  return a || b;
}
/// `a` and not `b`.
PBVR_HD inline bool maskAndNot(bool a, bool b) {
  return a && !b;
}
/// True when any lane of the mask is set: lets a template stop early, as the
/// scalar code always did (a SIMD batch stops only when every lane may).
PBVR_HD inline bool anyLane(bool m) {
  return m;
}

// --- selects: `m ? a : b` per lane ---
PBVR_HD inline float select(bool m, float a, float b) {
  return m ? a : b;
}
PBVR_HD inline std::int32_t select(bool m, std::int32_t a, std::int32_t b) {
  return m ? a : b;
}

// --- conversions ---
/// Exact for |v| < 2^24, which is all the templates convert.
PBVR_HD inline float toFloat(std::int32_t v) {
  return static_cast<float>(v);
}
/// Truncation toward zero; only called where the value fits (the templates
/// check the range first or clamp it).
PBVR_HD inline std::int32_t truncToInt(float v) {
  return static_cast<std::int32_t>(v);
}
PBVR_HD inline std::int32_t asSigned(std::uint32_t v) {
  return static_cast<std::int32_t>(v);
}
PBVR_HD inline std::uint32_t asUnsigned(std::int32_t v) {
  return static_cast<std::uint32_t>(v);
}
PBVR_HD inline std::uint32_t bitsOf(float v) {
  return floatBits(v);
}

// --- arithmetic the operators do not cover ---
PBVR_HD inline std::int32_t minLane(std::int32_t a, std::int32_t b) {
  return a < b ? a : b;
}
PBVR_HD inline float sqrtLane(float v) {
  return ::sqrtf(v);
}

/// The high and low words of the 64-bit product a * m (Philox's mulhilo).
PBVR_HD inline void mulHiLo(std::uint32_t a, std::uint32_t m, std::uint32_t& hi,
                            std::uint32_t& lo) {
#if defined(__CUDA_ARCH__)
  hi = __umulhi(a, m);
  lo = a * m;
#else
  const std::uint64_t product = static_cast<std::uint64_t>(a) * m;
  hi = static_cast<std::uint32_t>(product >> 32);
  lo = static_cast<std::uint32_t>(product);
#endif
}

/// table[index * stride] per lane (a SIMD lane gathers).
PBVR_HD inline float gatherLane(const float* table, std::int32_t index, int stride) {
  return table[index * stride];
}

}  // namespace pbvr::detail
