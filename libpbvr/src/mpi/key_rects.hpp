// pbvr: rectangles of subpixel keys, and copying or min-merging them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "pbvr/keys.hpp"

namespace pbvr::mpi::detail {

/// Subpixels [x0, x1) x [y0, y1) of a frame's (width * l) x (height * l) keys.
struct SubpixelRect {
  std::int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::int64_t width() const { return x1 - x0; }
  std::int64_t height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  std::uint64_t count() const {
    return empty() ? 0 : static_cast<std::uint64_t>(width()) * static_cast<std::uint64_t>(height());
  }
};

inline SubpixelRect intersect(const SubpixelRect& a, const SubpixelRect& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

/// A region's pixels widened by `margin` pixels on each side, clamped to
/// the image, as subpixels (empty for an empty region).
inline SubpixelRect keyRect(const PixelRect& region, int margin, int width, int height, int level) {
  if (region.width <= 0 || region.height <= 0) return {};
  const std::int64_t x0 = std::max(region.x - margin, 0);
  const std::int64_t y0 = std::max(region.y - margin, 0);
  const std::int64_t x1 = std::min(region.x + region.width + margin, width);
  const std::int64_t y1 = std::min(region.y + region.height + margin, height);
  return {x0 * level, y0 * level, x1 * level, y1 * level};
}

/// The KeyFrame tile `tile` (KeyFrame::kTileSize subpixels a side, clipped
/// to the frame).
inline SubpixelRect tileRect(const KeyFrame& keys, std::uint64_t tile) {
  const std::int64_t size = KeyFrame::kTileSize;
  const auto tx = static_cast<std::int64_t>(tile % static_cast<std::uint64_t>(keys.tilesX()));
  const auto ty = static_cast<std::int64_t>(tile / static_cast<std::uint64_t>(keys.tilesX()));
  return {tx * size, ty * size, std::min<std::int64_t>((tx + 1) * size, keys.widthSub()),
          std::min<std::int64_t>((ty + 1) * size, keys.heightSub())};
}

/// `rect` of the frame's keys, row after row, appended to `out`.
inline void appendRect(const KeyFrame& keys, const SubpixelRect& rect,
                       std::vector<std::uint64_t>& out) {
  const auto stride = static_cast<std::int64_t>(keys.widthSub());
  for (std::int64_t y = rect.y0; y < rect.y1; ++y) {
    const std::uint64_t* row = keys.keys.data() + y * stride;
    out.insert(out.end(), row + rect.x0, row + rect.x1);
  }
}

/// dst = min(dst, src) over a width x height block (row strides in keys).
inline void minBlock(std::uint64_t* dst, std::int64_t dstStride, const std::uint64_t* src,
                     std::int64_t srcStride, std::int64_t width, std::int64_t height) {
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      dst[y * dstStride + x] = std::min(dst[y * dstStride + x], src[y * srcStride + x]);
}

/// The own region's keys `own` (laid out over `ownRect`) min-merged with the
/// block `part` (a sub-rectangle of ownRect) read from `src` with `srcStride`.
inline void mergeInto(std::vector<std::uint64_t>& own, const SubpixelRect& ownRect,
                      const SubpixelRect& part, const std::uint64_t* src, std::int64_t srcStride) {
  minBlock(own.data() + (part.y0 - ownRect.y0) * ownRect.width() + (part.x0 - ownRect.x0),
           ownRect.width(), src, srcStride, part.width(), part.height());
}

/// A tile's header word in a message: its index, and this bit when its keys
/// come packed (appendPart).
inline constexpr std::uint64_t kPackedTile = 1ull << 63;
static_assert(KeyFrame::kTileSize * KeyFrame::kTileSize <= 0x10000, "positions fit 16 bits");

/// Appends `part` of the frame's keys (at most a tile) to `message`: row
/// after row, or, where that is shorter (few particles in the tile: at l >= 2
/// most of its subpixels are empty), packed: the count n of keys that are
/// not empty, their positions in the part (row-major, 16 bits each, 4 to a
/// word), then the n keys. Returns whether it packed.
inline bool appendPart(const KeyFrame& keys, const SubpixelRect& part,
                       std::vector<std::uint64_t>& message) {
  const auto stride = static_cast<std::int64_t>(keys.widthSub());
  std::uint64_t filled = 0;
  for (std::int64_t y = part.y0; y < part.y1; ++y)
    for (std::int64_t x = part.x0; x < part.x1; ++x)
      filled += keys.keys[static_cast<std::size_t>(y * stride + x)] != kEmptySubpixelKey;
  if (1 + (filled + 3) / 4 + filled >= part.count()) {
    appendRect(keys, part, message);
    return false;
  }
  message.push_back(filled);
  const std::size_t positions = message.size();
  message.resize(positions + (filled + 3) / 4, 0);
  std::uint64_t k = 0;
  for (std::int64_t y = part.y0; y < part.y1; ++y)
    for (std::int64_t x = part.x0; x < part.x1; ++x) {
      const std::uint64_t key = keys.keys[static_cast<std::size_t>(y * stride + x)];
      if (key == kEmptySubpixelKey) continue;
      const auto at = static_cast<std::uint64_t>((y - part.y0) * part.width() + (x - part.x0));
      message[positions + k / 4] |= at << (16 * (k % 4));
      message.push_back(key);
      ++k;
    }
  return true;
}

/// What mergePart returns for a message too short or a position outside the part.
inline constexpr std::size_t kBadPart = ~std::size_t{0};

/// Min-merges the part appendPart wrote at in[at] (after its header word)
/// into `dst`, the part's first key in a buffer of row stride `dstStride`.
/// Returns where the next header is, or kBadPart.
inline std::size_t mergePart(const std::vector<std::uint64_t>& in, std::size_t at, bool packed,
                             const SubpixelRect& part, std::uint64_t* dst, std::int64_t dstStride) {
  const std::uint64_t count = part.count();
  if (!packed) {
    if (at + count > in.size()) return kBadPart;
    minBlock(dst, dstStride, in.data() + at, part.width(), part.width(), part.height());
    return at + count;
  }
  if (at >= in.size()) return kBadPart;
  const std::uint64_t n = in[at++];
  const std::uint64_t words = (n + 3) / 4;
  if (n > count || at + words + n > in.size()) return kBadPart;
  const std::uint64_t* positions = in.data() + at;
  const std::uint64_t* packedKeys = positions + words;
  for (std::uint64_t k = 0; k < n; ++k) {
    const auto p = static_cast<std::int64_t>((positions[k / 4] >> (16 * (k % 4))) & 0xffffu);
    if (p >= static_cast<std::int64_t>(count)) return kBadPart;
    std::uint64_t& slot = dst[(p / part.width()) * dstStride + p % part.width()];
    slot = std::min(slot, packedKeys[k]);
  }
  return at + words + n;
}

}  // namespace pbvr::mpi::detail
