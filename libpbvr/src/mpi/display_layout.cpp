// pbvr: which rank superimposes which pixels.
#include <string>

#include "pbvr/mpi.hpp"

namespace pbvr::mpi {
namespace {

/// Part k of n of [0, length): [k * length / n, (k + 1) * length / n).
int share(int length, int n, int k) {
  return static_cast<int>(static_cast<std::int64_t>(length) * k / n);
}

bool overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

}  // namespace

DisplayLayout DisplayLayout::rowBands(int width, int height, int ranks) {
  if (ranks < 1) throw InvalidArgumentError("a layout needs at least one rank");
  DisplayLayout layout{width, height, {}};
  for (int r = 0; r < ranks; ++r) {
    const int y0 = share(height, ranks, r), y1 = share(height, ranks, r + 1);
    layout.regions.push_back(y1 > y0 ? PixelRect{0, y0, width, y1 - y0} : PixelRect{});
  }
  return layout;
}

DisplayLayout DisplayLayout::wallTiles(int width, int height, int columns, int rows, int ranks) {
  if (columns < 1 || rows < 1 || columns > width || rows > height)
    throw InvalidArgumentError("a wall of " + std::to_string(columns) + "x" + std::to_string(rows) +
                               " tiles does not fit a " + std::to_string(width) + "x" +
                               std::to_string(height) + " image");
  if (static_cast<std::int64_t>(columns) * rows > ranks)
    throw InvalidArgumentError("a wall of " + std::to_string(columns) + "x" + std::to_string(rows) +
                               " tiles needs as many ranks, not " + std::to_string(ranks));
  DisplayLayout layout{width, height, std::vector<PixelRect>(static_cast<std::size_t>(ranks))};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const int x0 = share(width, columns, i), y0 = share(height, rows, j);
      layout.regions[static_cast<std::size_t>(j * columns + i)] = {
          x0, y0, share(width, columns, i + 1) - x0, share(height, rows, j + 1) - y0};
    }
  return layout;
}

void DisplayLayout::validate(int ranks) const {
  if (static_cast<int>(regions.size()) != ranks)
    throw InvalidArgumentError("the layout has " + std::to_string(regions.size()) +
                               " regions for " + std::to_string(ranks) + " ranks");
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const PixelRect& a = regions[r];
    if (a.width == 0 || a.height == 0) continue;
    if (a.x < 0 || a.y < 0 || a.width < 0 || a.height < 0 ||
        static_cast<std::int64_t>(a.x) + a.width > width ||
        static_cast<std::int64_t>(a.y) + a.height > height)
      throw InvalidArgumentError("region " + std::to_string(r) + " is not inside the " +
                                 std::to_string(width) + "x" + std::to_string(height) + " image");
    for (std::size_t s = 0; s < r; ++s)
      if (regions[s].width > 0 && regions[s].height > 0 && overlap(a, regions[s]))
        throw InvalidArgumentError("regions " + std::to_string(s) + " and " + std::to_string(r) +
                                   " overlap");
  }
}

const char* compositingName(Compositing compositing) {
  switch (compositing) {
    case Compositing::Auto:
      return "auto";
    case Compositing::Dense:
      return "dense";
    case Compositing::Sparse:
      return "sparse";
    case Compositing::BinarySwap:
      return "binary-swap";
    case Compositing::IceT:
      return "icet";
    case Compositing::RadixK:
      break;
  }
  return "radix-k";
}

Compositing parseCompositing(const std::string& name) {
  if (name == "auto") return Compositing::Auto;
  if (name == "dense") return Compositing::Dense;
  if (name == "sparse") return Compositing::Sparse;
  if (name == "binary-swap") return Compositing::BinarySwap;
  if (name == "radix-k") return Compositing::RadixK;
  if (name == "icet") return Compositing::IceT;
  throw InvalidArgumentError("unknown compositing '" + name +
                             "' (choose auto, dense, sparse, binary-swap, radix-k or icet)");
}

}  // namespace pbvr::mpi
