// pbvr-render: a display wall of ROWS x COLS tiles of W x H pixels with
// mullions (the bezels) of M pixels between them, as ParaView's
// --tile-dimensions and --tile-mullion lay one out. The wall is rendered as
// one image of COLS*W + (COLS-1)*M by ROWS*H + (ROWS-1)*M pixels through one
// camera, and tile (r, c) is its crop at x = c*(W + M), y = r*(H + M): the
// pixels behind the mullions are never shown.
#pragma once

#include <string>
#include <vector>

#include "pbvr/image.hpp"
#include "pbvr/keys.hpp"

namespace pbvr::cli {

struct DisplayWall {
  int rows = 1, columns = 1;
  int tileWidth = 0, tileHeight = 0;
  int mullion = 0;

  int tiles() const { return rows * columns; }
  int width() const { return columns * tileWidth + (columns - 1) * mullion; }
  int height() const { return rows * tileHeight + (rows - 1) * mullion; }
  /// Tile `index`, row-major from the top left, from 0.
  PixelRect tile(int index) const;
};

/// `pattern` with its "%d" replaced by `index` (a pattern without one is
/// returned as it is: a wall of one tile).
std::string tilePath(const std::string& pattern, int index);

/// The pixels of `rect` of `image`.
Image cropImage(const Image& image, const PixelRect& rect);

/// The whole wall as it is seen: the tiles in place and the mullions black.
Image wallOverview(const DisplayWall& wall, const std::vector<Image>& tiles);

}  // namespace pbvr::cli
