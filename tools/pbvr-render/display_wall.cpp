// pbvr-render: display wall geometry and its tiles' images.
#include "display_wall.hpp"

#include <algorithm>

namespace pbvr::cli {

PixelRect DisplayWall::tile(int index) const {
  const int r = index / columns, c = index % columns;
  return {c * (tileWidth + mullion), r * (tileHeight + mullion), tileWidth, tileHeight};
}

std::string tilePath(const std::string& pattern, int index) {
  const std::size_t at = pattern.find("%d");
  if (at == std::string::npos) return pattern;
  return pattern.substr(0, at) + std::to_string(index) + pattern.substr(at + 2);
}

Image cropImage(const Image& image, const PixelRect& rect) {
  Image out(rect.width, rect.height);
  for (int y = 0; y < rect.height; ++y)
    std::copy_n(
        image.pixels.begin() + static_cast<std::ptrdiff_t>(rect.y + y) * image.width + rect.x,
        rect.width, out.pixels.begin() + static_cast<std::ptrdiff_t>(y) * rect.width);
  return out;
}

Image wallOverview(const DisplayWall& wall, const std::vector<Image>& tiles) {
  Image out(wall.width(), wall.height());
  std::fill(out.pixels.begin(), out.pixels.end(), Rgba{0.0f, 0.0f, 0.0f, 1.0f});
  for (int t = 0; t < wall.tiles() && t < static_cast<int>(tiles.size()); ++t) {
    const PixelRect rect = wall.tile(t);
    const Image& tile = tiles[static_cast<std::size_t>(t)];
    for (int y = 0; y < rect.height; ++y)
      std::copy_n(
          tile.pixels.begin() + static_cast<std::ptrdiff_t>(y) * rect.width, rect.width,
          out.pixels.begin() + static_cast<std::ptrdiff_t>(rect.y + y) * out.width + rect.x);
  }
  return out;
}

}  // namespace pbvr::cli
