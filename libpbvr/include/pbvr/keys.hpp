// pbvr: frames as subpixel keys, for compositing over processes.
//
// A frame's subpixel z-buffer holds 64-bit keys (depth bits high, payload
// low; docs/architecture.md, decision 4): the nearest particle is the
// minimum, so the per-subpixel minimum over processes that rendered parts of
// one mesh is exactly the z-buffer of the whole mesh, and superimposing it
// gives the whole mesh's image bit for bit. Renderer::renderKeys renders a
// part's keys, Renderer::superimposeKeys turns (composited) keys into pixels;
// pbvr/mpi.hpp does the compositing between them.
#pragma once

#include <cstdint>
#include <vector>

#include "pbvr/image.hpp"
#include "pbvr/stats.hpp"

namespace pbvr {

/// The empty subpixel's key: no particle landed there.
inline constexpr std::uint64_t kEmptySubpixelKey = ~0ull;

/// The exact sum of cells' expected candidates in 128-bit fixed point (the
/// budget's, core/budget.hpp): processes add their parts exactly, in any order.
struct CandidateSum {
  std::uint64_t hi = 0, lo = 0;
  void add(const CandidateSum& other) {
    lo += other.lo;
    hi += other.hi + (lo < other.lo ? 1 : 0);
  }
  bool operator==(const CandidateSum&) const = default;
};

/// What a part's frame needs of the whole mesh, so that its cells get the
/// means the whole mesh's frame gives them.
struct DomainTotals {
  /// The whole mesh's V_grid: the rounded sum of the parts' exact volume sums
  /// (Scene::volumeSum); > 0.
  double totalVolume = 0.0;
  /// Opacity-correct mode: the whole mesh's expected candidates for this
  /// frame (the sum of the parts' Renderer::expectedCandidates), which the
  /// budget's cap scales by. Unused in paper mode, whose scale is 1.
  CandidateSum expectedCandidates;
};

/// A frame's subpixel keys: (width * l) x (height * l), row-major, row 0 at
/// the top; kEmptySubpixelKey where no particle landed.
struct KeyFrame {
  /// Tiles of kTileSize x kTileSize subpixels record whether any key in them
  /// is not empty, so that a compositor can send only those.
  static constexpr int kTileSize = 32;

  int width = 0, height = 0, level = 0;  // pixels and subpixel level
  std::vector<std::uint64_t> keys;
  /// Per tile, row-major over tilesX() x tilesY(): 1 when it holds a key.
  std::vector<std::uint8_t> touched;
  FrameStats stats;

  int widthSub() const { return width * level; }
  int heightSub() const { return height * level; }
  int tilesX() const { return (widthSub() + kTileSize - 1) / kTileSize; }
  int tilesY() const { return (heightSub() + kTileSize - 1) / kTileSize; }
};

}  // namespace pbvr
