// pbvr: transfer-function lookup (TfView: core/kernel_views.hpp).
#pragma once

#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/particle_math.hpp"
#include "pbvr/color.hpp"

namespace pbvr::detail {

PBVR_HD inline Rgba lerp(const Rgba& a, const Rgba& b, float f) {
  return {lerpLane(a.r, b.r, f), lerpLane(a.g, b.g, f), lerpLane(a.b, b.b, f),
          lerpLane(a.a, b.a, f)};
}

/// Linear interpolation between table entries, clamped at both ends; NaN maps
/// to the first entry. Its opacity is tfOpacity's (core/particle_math.inl).
PBVR_HD inline Rgba lookupTf(const TfView& tf, float scalar) {
  const TfPosition<float> p = tfPosition(tf, scalar);
  return lerp(tf.table[p.entry], tf.table[p.entry + 1], p.fraction);
}

}  // namespace pbvr::detail
