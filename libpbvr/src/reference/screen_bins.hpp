// pbvr reference: which cells each screen tile's rays can hit.
//
// Every non-degenerate cell with a part between the near and far planes is
// projected to a bounding box in pixel coordinates (perspective: of the part
// in front of the near plane, so every projected point has positive depth),
// and listed in each tile of tileSize x tileSize pixels that the box touches.
// A ray can only hit a cell whose box contains the ray's pixel coordinates.
#pragma once

#include <cstdint>
#include <vector>

#include "pbvr/scene.hpp"
#include "reference/tet_intersect.hpp"
#include "reference/view_rays.hpp"

namespace pbvr::detail {

/// Pixel-coordinate box, widened by a margin against rounding.
struct ScreenBox {
  double uMin, uMax, vMin, vMax;
};

struct VisibleCells {
  std::vector<ScreenBox> box;
  std::vector<TetGeometry> geometry;
};

struct ScreenBins {
  int tileSize = 16;
  int tilesX = 0, tilesY = 0;
  std::vector<std::int64_t> offsets;  // tile t lists cells[offsets[t] .. offsets[t+1])
  std::vector<std::int32_t> cells;    // indices into VisibleCells, ascending per tile
};

/// The cells that can appear in a width x height image, with their geometry
/// in double (from the Scene's float arrays).
VisibleCells findVisibleCells(const Scene& scene, const ViewRays& view, int width, int height,
                              int threads);

ScreenBins binCells(const VisibleCells& cells, int width, int height, int tileSize);

}  // namespace pbvr::detail
