// pbvr: 64-bit subpixel keys (docs/architecture.md, decision 4).
//
// key = depth bits << 32 | payload. A non-negative float's bits order like
// unsigned integers, so the minimum key is the nearest particle, and ties in
// depth resolve by payload: the result never depends on arrival order.
#pragma once

#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"
#include "core/particle_math.hpp"

namespace pbvr::detail {

inline constexpr std::uint64_t kEmptyKey = ~0ull;

/// `depth` must be >= 0 (the projection guarantees depth >= near > 0).
PBVR_HD inline std::uint64_t makeKey(float depth, std::uint32_t payload) {
  return (static_cast<std::uint64_t>(floatBits(depth)) << 32) | payload;
}
PBVR_HD inline float keyDepth(std::uint64_t key) {
  return bitsToFloat(static_cast<std::uint32_t>(key >> 32));
}
PBVR_HD inline std::uint32_t keyPayload(std::uint64_t key) {
  return static_cast<std::uint32_t>(key);
}

/// Pre-classification payload: 8-bit RGB (alpha has already decided emission).
PBVR_HD inline std::uint32_t packRgb8(float r, float g, float b) {
  return packRgb8Lanes(r, g, b);  // core/particle_math.inl
}
PBVR_HD inline float unpackChannel8(std::uint32_t payload, int channel) {
  return static_cast<float>((payload >> (8 * channel)) & 0xffu) * (1.0f / 255.0f);
}

}  // namespace pbvr::detail
