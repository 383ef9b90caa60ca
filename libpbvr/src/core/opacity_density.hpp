// pbvr: the opacity-correct particle density (docs/architecture.md, decision 7).
//
// A TF opacity alpha is that of a slab of thickness d, so the extinction is
// sigma = -ln(1 - alpha) / d. For the first particle along a subpixel's
// frustum to follow the volume rendering integral, the particle density must
// be n = sigma / (A_sub(z) cos(theta)): the frustum's cross-section
// perpendicular to the ray is A_sub(z) cos(theta), A_sub(z) = (z / f)^2 at view
// depth z with f the focal length in subpixels (perspective), 1 / f^2
// (orthographic). Writing t for the distance from the eye, cos(theta) = z / t
// and
//     n(x) = f^2 / d * sigma_u(x) * w(x),  sigma_u = -ln(1 - alpha),
//     w = t / z^3 (perspective), w = 1 (orthographic).
// Each cell gets Poisson(V * f^2 / d * g) candidates, g an upper bound of
// sigma_u * w over the cell's part in the view, and keeps a candidate with
// probability sigma_u * w / g: exact thinning.
#pragma once

#include <cmath>

#include "core/det_math.hpp"
#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/particle_math.hpp"
#include "core/projection.hpp"
#include "core/tf_lookup.hpp"
#include "pbvr/render_settings.hpp"

namespace pbvr::detail {

/// Relative margin on every bound: the particle's arithmetic is float, so its
/// value can exceed a bound computed from the corners by a few ulp.
inline constexpr double kBoundMargin = 1.0 + 1e-5;

/// sigma * d = -ln(1 - alpha), alpha clamped to [0, kMaxCorrectOpacity].
PBVR_HD inline double unitExtinction(float alpha) {
  const float a = clampOpacity(alpha);
  return a > 0.0f ? -detLog(1.0 - static_cast<double>(a)) : 0.0;
}

/// The largest opacity lookupTf returns for a scalar in [lo, hi]: the table
/// is linear between entries, so the maximum is at an end or at an entry.
PBVR_HD inline float maxTfOpacity(const TfView& tf, float lo, float hi) {
  float best = lookupTf(tf, lo).a;
  const float atHi = lookupTf(tf, hi).a;
  best = atHi > best ? atHi : best;
  const float last = static_cast<float>(tf.size - 1);
  float xLo = (lo - tf.rangeMin) * tf.scale, xHi = (hi - tf.rangeMin) * tf.scale;
  xLo = xLo > 0.0f ? (xLo < last ? xLo : last) : 0.0f;  // also inf and NaN
  xHi = xHi < last ? xHi : last;
  for (int k = static_cast<int>(xLo) + 1; static_cast<float>(k) < xHi; ++k)
    best = tf.table[k].a > best ? tf.table[k].a : best;
  return best;
}

/// View-space corner coordinates of a cell.
struct CellInView {
  double xe[4], ye[4], z[4], t[4];
};

PBVR_HD inline CellInView cellInView(const ProjectionView& v, const float x[4], const float y[4],
                                     const float z[4]) {
  CellInView out;
  for (int k = 0; k < 4; ++k) {
    const double dx = static_cast<double>(x[k]) - v.eye[0];
    const double dy = static_cast<double>(y[k]) - v.eye[1];
    const double dz = static_cast<double>(z[k]) - v.eye[2];
    out.xe[k] = dx * v.right[0] + dy * v.right[1] + dz * v.right[2];
    out.ye[k] = dx * v.up[0] + dy * v.up[1] + dz * v.up[2];
    out.z[k] = dx * v.forward[0] + dy * v.forward[1] + dz * v.forward[2];
    out.t[k] = sqrt(dx * dx + dy * dy + dz * dz);
  }
  return out;
}

/// True when the whole cell lies beyond one plane of the view frustum (of
/// the window's, ProjectionView::windowX).
PBVR_HD inline bool outsideView(const ProjectionView& v, const CellInView& c) {
  // The window's edges in subpixels from the image's centre: +-centerX and
  // +-centerY, exactly, for the whole image.
  const double rightEdge = static_cast<double>(v.windowX) + v.widthSub - v.centerX;
  const double leftEdge = static_cast<double>(v.windowX) - v.centerX;
  const double topEdge = v.centerY - static_cast<double>(v.windowY);
  const double bottomEdge = v.centerY - static_cast<double>(v.windowY) - v.heightSub;
  int right = 0, left = 0, below = 0, above = 0, nearer = 0, farther = 0;
  for (int k = 0; k < 4; ++k) {
    // The edges at the corner's depth, in view units times f.
    const double scale = v.orthographic ? 1.0 : c.z[k];
    right += c.xe[k] * v.focal > rightEdge * scale;
    left += c.xe[k] * v.focal < leftEdge * scale;
    above += c.ye[k] * v.focal > topEdge * scale;
    below += c.ye[k] * v.focal < bottomEdge * scale;
    nearer += c.z[k] < v.nearPlane;
    farther += c.z[k] > v.farPlane;
  }
  return right == 4 || left == 4 || above == 4 || below == 4 || nearer == 4 || farther == 4;
}

/// g: an upper bound of sigma_u * w over the cell's part inside the view, given
/// the largest opacity any of its particles can have; 0 when nothing of it
/// can be seen.
PBVR_HD inline double cellDensityBound(const ProjectionView& v, const CellInView& c,
                                       float maxOpacity) {
  const double sigma = unitExtinction(maxOpacity);
  if (!(sigma > 0.0) || outsideView(v, c)) return 0.0;
  if (v.orthographic) return sigma * kBoundMargin;
  double zMin = c.z[0], tMax = c.t[0];
  for (int k = 1; k < 4; ++k) {
    zMin = c.z[k] < zMin ? c.z[k] : zMin;
    tMax = c.t[k] > tMax ? c.t[k] : tMax;
  }
  // w = t / z^3 = 1 / (z^2 cos(theta)): z >= max(zMin, near) inside the cell
  // and the view; cos(theta) >= the image corner's, and >= zMin / tMax in the
  // cell (a convex cell's z and t are extreme at corners).
  const double zLow = zMin > v.nearPlane ? zMin : static_cast<double>(v.nearPlane);
  const double cornerX = v.centerX / v.focal, cornerY = v.centerY / v.focal;
  const double cosCorner = 1.0 / sqrt(1.0 + cornerX * cornerX + cornerY * cornerY);
  const double cosCell = zMin > 0.0 ? zMin / tMax : 0.0;
  const double cosLow = cosCell > cosCorner ? cosCell : cosCorner;
  return sigma / (zLow * zLow * cosLow) * kBoundMargin;
}

/// The opacity test of a candidate at view depth `depth`, distance
/// `distance` from the eye: keep it when u * bound < sigma_u * w.
PBVR_HD inline bool keepCandidate(const ProjectionView& v, double bound, float alpha, float depth,
                                  float distance, float u) {
  // Squeeze: a <= -ln(1 - a) <= a / (1 - a), so most candidates are decided
  // without the logarithm.
  const KeepSqueeze<double> s = squeezeCandidates<double>(v.orthographic != 0, bound,
                                                          clampOpacity(alpha), depth, distance, u);
  if (s.accept) return true;
  if (s.reject) return false;
  return s.threshold < unitExtinction(alpha) * s.weight;
}

}  // namespace pbvr::detail
