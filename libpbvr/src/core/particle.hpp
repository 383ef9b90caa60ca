// pbvr: one particle, from random numbers to a subpixel key.
//
// Both backends call these functions: the CPU loads a cell once and loops over
// its particles; the GPU gives each thread one particle. The arithmetic, and so
// the particle, is the same either way.
#pragma once

#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"
#include "core/key.hpp"
#include "core/opacity_density.hpp"
#include "core/projection.hpp"
#include "core/rng.hpp"
#include "core/tet_sampling.hpp"
#include "core/tf_lookup.hpp"
#include "pbvr/color.hpp"

namespace pbvr::detail {

/// Classification modes as plain integers for kernels (see pbvr::Classification).
enum ClassificationMode : int { kPost = 0, kPre = 1, kPixel = 2 };

/// A point's coordinates and scalar, for one 16-byte load (the CUDA backend
/// packs them; the CPU reads the separate arrays).
struct alignas(16) PackedPoint {
  float x, y, z, scalar;
};

/// The scene in the backend's memory space.
struct SceneView {
  const float* px;
  const float* py;
  const float* pz;
  const std::int32_t* tets;  // 4 per cell
  const float* scalar;       // per point
  const Rgba* vertexColor;   // per point, TF applied (pre-classification only)
  /// Per cell (cellBound below): paper mode, the largest opacity of its
  /// particles; opacity-correct mode, its density bound g.
  const double* cellBound;
  std::int64_t cellCount;
  /// px, py, pz and scalar packed per point, or null (then they are read).
  const PackedPoint* packed = nullptr;
};

/// What every particle of a frame shares.
struct ParticleFrame {
  std::uint64_t seed;
  TfView tf;
  ProjectionView projection;
  int classification;  // ClassificationMode
  int density;         // DensityMode
};

/// A cell's corners, loaded once for all of its particles.
struct CellData {
  float x[4], y[4], z[4];
  float scalar[4];
  Rgba color[4];  // pre-classification only
  double bound;   // SceneView::cellBound (0 when `withBound` is false)
};

PBVR_HD inline CellData loadCell(const SceneView& scene, std::int64_t cell, int classification,
                                 bool withBound = true) {
  CellData data;
  data.bound = withBound ? scene.cellBound[cell] : 0.0;
  for (int corner = 0; corner < 4; ++corner) {
    const std::int32_t point = scene.tets[4 * cell + corner];
    if (scene.packed != nullptr) {
      const PackedPoint q = scene.packed[point];
      data.x[corner] = q.x;
      data.y[corner] = q.y;
      data.z[corner] = q.z;
      data.scalar[corner] = q.scalar;
    } else {
      data.x[corner] = scene.px[point];
      data.y[corner] = scene.py[point];
      data.z[corner] = scene.pz[point];
      data.scalar[corner] = scene.scalar[point];
    }
    if (classification == kPre) data.color[corner] = scene.vertexColor[point];
  }
  return data;
}

PBVR_HD inline float weigh(const Barycentric& w, const float v[4]) {
  return w.w0 * v[0] + w.w1 * v[1] + w.w2 * v[2] + w.w3 * v[3];
}

struct ParticleResult {
  bool emitted;  // passed the opacity test
  bool inView;   // emitted and inside the view
  std::uint64_t subpixel;
  std::uint64_t key;
  int column, row;  // the subpixel's coordinates (projection.hpp)
};

/// The largest opacity a particle of the cell can have: the TF's maximum over
/// the cell's scalar range, or (pre-classification) the largest corner opacity.
PBVR_HD inline float cellMaxOpacity(const CellData& cell, const TfView& tf, int classification) {
  if (classification == kPre) {
    float best = cell.color[0].a;
    for (int k = 1; k < 4; ++k) best = cell.color[k].a > best ? cell.color[k].a : best;
    return best;
  }
  float lo = cell.scalar[0], hi = cell.scalar[0];
  for (int k = 1; k < 4; ++k) {
    lo = cell.scalar[k] < lo ? cell.scalar[k] : lo;
    hi = cell.scalar[k] > hi ? cell.scalar[k] : hi;
  }
  return maxTfOpacity(tf, lo, hi);
}

/// SceneView::cellBound of a cell with volume > 0. Paper mode: the largest
/// opacity of its particles, a, so that the cell gets V * p_max / V_grid * a
/// candidates, each kept with probability alpha / a: the same expected
/// particles as V * p_max / V_grid candidates kept with probability alpha,
/// without drawing the ones the TF would reject anyway (a cell whose scalar
/// range is transparent gets none). It does not depend on the view.
/// Opacity-correct mode: the density bound g (0 when the cell is outside the
/// view or its scalar range is transparent).
PBVR_HD inline double cellBound(const SceneView& scene, std::int64_t cell,
                                const ParticleFrame& frame) {
  const CellData data = loadCell(scene, cell, frame.classification, false);
  const float maxOpacity = cellMaxOpacity(data, frame.tf, frame.classification);
  if (frame.density == kPaperDensity) return maxOpacity > 0.0f ? maxOpacity : 0.0f;
  const CellInView corners = cellInView(frame.projection, data.x, data.y, data.z);
  return cellDensityBound(frame.projection, corners, maxOpacity);
}

/// Paper mode: true when no particle of the cell can land in the view, so
/// that its candidates need not be drawn (the opacity-correct mode's bound is
/// already 0 for such cells). The budget stays independent of the camera.
PBVR_HD inline bool cellCulled(const CellData& cell, const ParticleFrame& frame) {
  return frame.density == kPaperDensity &&
         outsideView(frame.projection, cellInView(frame.projection, cell.x, cell.y, cell.z));
}

/// Particle `index` of `cell`: position by Glassner's fold, scalar by
/// barycentric interpolation (seed, Eq. 8), emission by thinning to the
/// opacity (paper mode) or to the opacity-correct density (which
/// needs the depth, so it projects first), then projection.
PBVR_HD inline ParticleResult sampleParticle(const CellData& cell, const ParticleFrame& frame,
                                             std::uint64_t cellId, std::uint64_t index) {
  const RandomWords r = randomWords(frame.seed, cellId, index, RandomPurpose::Particle);
  const Barycentric w =
      glassnerFold(unitOpenFloat(r.w[0]), unitOpenFloat(r.w[1]), unitOpenFloat(r.w[2]));
  const float scalar = weigh(w, cell.scalar);

  float alpha;
  std::uint32_t payload;
  if (frame.classification == kPre) {
    const float red[4] = {cell.color[0].r, cell.color[1].r, cell.color[2].r, cell.color[3].r};
    const float green[4] = {cell.color[0].g, cell.color[1].g, cell.color[2].g, cell.color[3].g};
    const float blue[4] = {cell.color[0].b, cell.color[1].b, cell.color[2].b, cell.color[3].b};
    const float opacity[4] = {cell.color[0].a, cell.color[1].a, cell.color[2].a, cell.color[3].a};
    alpha = weigh(w, opacity);
    payload = packRgb8(weigh(w, red), weigh(w, green), weigh(w, blue));
  } else {
    alpha = lookupTf(frame.tf, scalar).a;
    payload = floatBits(scalar);  // the colour is looked up when superimposing
  }

  ParticleResult result{false, false, 0, kEmptyKey, 0, 0};
  const float u = unitOpenFloat(r.w[3]);
  const float px = weigh(w, cell.x), py = weigh(w, cell.y), pz = weigh(w, cell.z);
  Projected p;
  if (frame.density == kOpacityDensity) {
    p = projectPoint(frame.projection, px, py, pz);
    if (!p.inView) return result;
    const float dx = px - frame.projection.eye[0], dy = py - frame.projection.eye[1],
                dz = pz - frame.projection.eye[2];
    const float distance = ::sqrtf(dx * dx + dy * dy + dz * dz);
    if (!keepCandidate(frame.projection, cell.bound, alpha, p.depth, distance, u)) return result;
    result.emitted = true;
  } else {
    // u * a < alpha: kept with probability alpha / a (cellBound).
    if (!(u * static_cast<float>(cell.bound) < alpha)) return result;
    result.emitted = true;
    p = projectPoint(frame.projection, px, py, pz);
    if (!p.inView) return result;
  }
  result.inView = true;
  result.subpixel = p.subpixel;
  result.column = p.column;
  result.row = p.row;
  result.key = makeKey(p.depth, payload);
  return result;
}

}  // namespace pbvr::detail
