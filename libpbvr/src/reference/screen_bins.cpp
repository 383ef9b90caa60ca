#include "reference/screen_bins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpu/parallel_for.hpp"

namespace pbvr::detail {
namespace {

/// Pixels; rays at a box's edge graze the cell (a measure-zero segment), so the
/// margin (plus a relative part) only keeps rounding from dropping rays that
/// pass just inside.
constexpr double kBoxMargin = 1e-6;

std::array<Point3, 4> cellVertices(const Scene& scene, std::int64_t cell) {
  std::array<Point3, 4> v;
  for (int corner = 0; corner < 4; ++corner) {
    const auto p =
        static_cast<std::size_t>(scene.tets()[static_cast<std::size_t>(4 * cell + corner)]);
    v[corner] = {scene.px()[p], scene.py()[p], scene.pz()[p]};
  }
  return v;
}

/// False when no part of the cell lies between the near and far planes or
/// inside the image.
bool screenBox(const std::array<Point3, 4>& v, const ViewRays& view, int width, int height,
               ScreenBox* box) {
  double depth[4];
  int inFront = 0, beyond = 0;
  for (int k = 0; k < 4; ++k) {
    depth[k] = view.depth(v[k]);
    if (depth[k] >= view.nearPlane) ++inFront;
    if (depth[k] > view.farPlane) ++beyond;
  }
  if (inFront == 0 || beyond == 4) return false;
  double uMin = std::numeric_limits<double>::infinity(), uMax = -uMin;
  double vMin = uMin, vMax = -uMin;
  const auto add = [&](const Point3& p) {
    double u, w;
    view.project(p, &u, &w);
    uMin = std::min(uMin, u);
    uMax = std::max(uMax, u);
    vMin = std::min(vMin, w);
    vMax = std::max(vMax, w);
  };
  for (int k = 0; k < 4; ++k) {
    if (view.orthographic || depth[k] >= view.nearPlane) add(v[k]);
    if (view.orthographic) continue;
    // Perspective: the part in front of the near plane is the hull of the
    // vertices there and of the edges' crossings of the plane.
    for (int j = k + 1; j < 4; ++j) {
      if ((depth[k] < view.nearPlane) == (depth[j] < view.nearPlane)) continue;
      const double f = (view.nearPlane - depth[k]) / (depth[j] - depth[k]);
      add({v[k][0] + f * (v[j][0] - v[k][0]), v[k][1] + f * (v[j][1] - v[k][1]),
           v[k][2] + f * (v[j][2] - v[k][2])});
    }
  }
  if (!(std::isfinite(uMin) && std::isfinite(uMax) && std::isfinite(vMin) && std::isfinite(vMax))) {
    // A vertex barely in front of a tiny near plane projects to infinity: the
    // whole image, to be safe.
    *box = {0.0, static_cast<double>(width), 0.0, static_cast<double>(height)};
    return true;
  }
  const double margin = kBoxMargin + 1e-12 * std::max({std::fabs(uMin), std::fabs(uMax),
                                                       std::fabs(vMin), std::fabs(vMax)});
  *box = {uMin - margin, uMax + margin, vMin - margin, vMax + margin};
  return box->uMax >= 0.0 && box->uMin <= width && box->vMax >= 0.0 && box->vMin <= height;
}

}  // namespace

VisibleCells findVisibleCells(const Scene& scene, const ViewRays& view, int width, int height,
                              int threads) {
  const std::int64_t cellCount = scene.cellCount();
  std::vector<ScreenBox> boxes(static_cast<std::size_t>(cellCount));
  std::vector<char> visible(static_cast<std::size_t>(cellCount), 0);
  parallelFor(threads, cellCount, 4096, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      const auto i = static_cast<std::size_t>(c);
      if (scene.cellVolume()[i] == 0.0) continue;  // degenerate: no particles either
      visible[i] = screenBox(cellVertices(scene, c), view, width, height, &boxes[i]) ? 1 : 0;
    }
  });
  std::vector<std::int32_t> index;
  for (std::int64_t c = 0; c < cellCount; ++c)
    if (visible[static_cast<std::size_t>(c)]) index.push_back(static_cast<std::int32_t>(c));
  VisibleCells out;
  out.box.resize(index.size());
  out.geometry.resize(index.size());
  parallelFor(threads, static_cast<std::int64_t>(index.size()), 4096,
              [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                  const auto i = static_cast<std::size_t>(k);
                  const std::int64_t cell = index[i];
                  std::array<double, 4> s;
                  for (int corner = 0; corner < 4; ++corner)
                    s[corner] = scene.scalar()[static_cast<std::size_t>(
                        scene.tets()[static_cast<std::size_t>(4 * cell + corner)])];
                  out.box[i] = boxes[static_cast<std::size_t>(cell)];
                  out.geometry[i] = makeTetGeometry(cellVertices(scene, cell), s);
                }
              });
  return out;
}

ScreenBins binCells(const VisibleCells& cells, int width, int height, int tileSize) {
  ScreenBins bins;
  bins.tileSize = tileSize;
  bins.tilesX = (width + tileSize - 1) / tileSize;
  bins.tilesY = (height + tileSize - 1) / tileSize;
  const auto tileRange = [&](double lo, double hi, int tiles, int* first, int* last) {
    *first = static_cast<int>(std::clamp(std::floor(lo / tileSize), 0.0, tiles - 1.0));
    *last = static_cast<int>(std::clamp(std::floor(hi / tileSize), 0.0, tiles - 1.0));
  };
  const std::size_t tileCount = static_cast<std::size_t>(bins.tilesX) * bins.tilesY;
  bins.offsets.assign(tileCount + 1, 0);
  // Two passes (count, then fill) in cell order, so each tile's list ascends.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int64_t> fill;
    if (pass == 1) {
      for (std::size_t t = 0; t < tileCount; ++t) bins.offsets[t + 1] += bins.offsets[t];
      bins.cells.resize(static_cast<std::size_t>(bins.offsets[tileCount]));
      fill.assign(bins.offsets.begin(), bins.offsets.end() - 1);
    }
    for (std::size_t c = 0; c < cells.box.size(); ++c) {
      const ScreenBox& b = cells.box[c];
      int x0, x1, y0, y1;
      tileRange(b.uMin, b.uMax, bins.tilesX, &x0, &x1);
      tileRange(b.vMin, b.vMax, bins.tilesY, &y0, &y1);
      for (int ty = y0; ty <= y1; ++ty)
        for (int tx = x0; tx <= x1; ++tx) {
          const std::size_t t = static_cast<std::size_t>(ty) * bins.tilesX + tx;
          if (pass == 0)
            ++bins.offsets[t + 1];
          else
            bins.cells[static_cast<std::size_t>(fill[t]++)] = static_cast<std::int32_t>(c);
        }
    }
  }
  return bins;
}

}  // namespace pbvr::detail
