// pbvr: one particle, from random numbers to a subpixel key.
//
// Both backends call these functions: the CPU loads a cell once and loops over
// its particles; the GPU gives each thread one particle. sampleParticle is the
// scalar lane of core/particle_math.inl's sampleLanes, which the CPU's SIMD
// samplers run on 8 or 16 candidates at a time: the arithmetic, and so the
// particle, is the same everywhere.
#pragma once

#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/key.hpp"
#include "core/opacity_density.hpp"
#include "core/particle_math.hpp"
#include "core/projection.hpp"
#include "core/rng.hpp"
#include "core/tet_sampling.hpp"
#include "core/tf_lookup.hpp"
#include "pbvr/color.hpp"

namespace pbvr::detail {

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
  /// A part of a larger mesh (pbvr::Subdomain): each cell's global id, or
  /// null for firstCellId + the local index. The random numbers are keyed by
  /// the global id, so a part draws the whole mesh's particles for its cells.
  const std::int64_t* cellIds = nullptr;
  std::int64_t firstCellId = 0;
};

/// The global id of local cell `cell`, which keys its random numbers.
PBVR_HD inline std::uint64_t globalCellId(const SceneView& scene, std::int64_t cell) {
  return static_cast<std::uint64_t>(scene.cellIds != nullptr ? scene.cellIds[cell]
                                                             : scene.firstCellId + cell);
}

/// A cell's corners, loaded once for all of its particles.
struct CellData {
  float x[4], y[4], z[4];
  float scalar[4];
  Rgba color[4];  // pre-classification only
  double bound;   // SceneView::cellBound (0 when `withBound` is false)
};

PBVR_HD inline CellData loadCell(const SceneView& scene, std::int64_t cell,
                                 ClassificationMode classification, bool withBound = true) {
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
  return weigh(w, v[0], v[1], v[2], v[3]);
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
PBVR_HD inline float cellMaxOpacity(const CellData& cell, const TfView& tf,
                                    ClassificationMode classification) {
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
  return cellDensityBound(wholeWindow(frame.projection), corners, maxOpacity);
}

/// True when no particle of the cell can land in the view, so that its
/// candidates need not be drawn: in paper mode, whose budget stays
/// independent of the camera, and for a region (the opacity-correct mode's
/// bound, the whole image's, is already 0 for cells outside the image).
PBVR_HD inline bool cellCulled(const CellData& cell, const ParticleFrame& frame) {
  return (frame.density == kPaperDensity || windowed(frame.projection)) &&
         outsideView(frame.projection, cellInView(frame.projection, cell.x, cell.y, cell.z));
}

/// One cell as the scalar lane of sampleLanes (core/particle_math.inl) reads it.
struct CellCorners {
  const CellData& cell;
  std::uint64_t id;  // global cell id

  PBVR_HD float corner(CornerValue value, int k) const {
    switch (value) {
      case kCornerX:
        return cell.x[k];
      case kCornerY:
        return cell.y[k];
      case kCornerZ:
        return cell.z[k];
      case kCornerScalar:
        return cell.scalar[k];
      case kCornerRed:
        return cell.color[k].r;
      case kCornerGreen:
        return cell.color[k].g;
      case kCornerBlue:
        return cell.color[k].b;
      case kCornerAlpha:
        break;
    }
    return cell.color[k].a;
  }
  PBVR_HD float paperBound() const { return static_cast<float>(cell.bound); }
  PBVR_HD std::uint32_t cellIdLow() const { return static_cast<std::uint32_t>(id); }
  PBVR_HD std::uint32_t cellIdHigh() const { return static_cast<std::uint32_t>(id >> 32); }
};

/// The opacity-correct test of sampleLanes for the scalar lane.
PBVR_HD inline bool keepCandidates(const CellCorners& cells, const ProjectionView& v, float alpha,
                                   float depth, float distance, float u, bool candidate) {
  return candidate && keepCandidate(v, cells.cell.bound, alpha, depth, distance, u);
}

/// Particle `index` of `cell`: position by Glassner's fold, scalar by
/// barycentric interpolation (seed, Eq. 8), emission by thinning to the
/// opacity (paper mode) or to the opacity-correct density (which
/// needs the depth, so it projects first), then projection.
PBVR_HD inline ParticleResult sampleParticle(const CellData& cell, const ParticleFrame& frame,
                                             std::uint64_t cellId, std::uint64_t index) {
  const SampledLanes<float> s =
      sampleLanes<float>(CellCorners{cell, cellId}, static_cast<std::uint32_t>(index),
                         static_cast<std::uint32_t>(index >> 32), true, frame,
                         FrameModes{frame.classification, frame.density});
  ParticleResult result{s.emitted, false, 0, kEmptyKey, 0, 0};
  if (!s.inView) return result;
  result.inView = true;
  result.subpixel = subpixelIndex(frame.projection, s.column, s.row);
  result.column = s.column;
  result.row = s.row;
  result.key = makeKey(s.depth, s.payload);
  return result;
}

}  // namespace pbvr::detail
