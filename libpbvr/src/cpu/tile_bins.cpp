#include "cpu/tile_bins.hpp"

#include <algorithm>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

// 32768 keys = 256 KiB per tile: the tile being resolved stays in L2 (1 MiB
// per core on the development machine) while its bin streams through, and a
// 2048-subpixel-wide frame has 64 tiles, so the writers' open blocks stay in
// cache during generation. Blocks of 512 entries (6 KiB) amortise taking a
// block and give the prefetcher long runs when resolving. On Blunt Fin
// (512x512, l = 4) tiles of 16K, 32K and 64K keys and blocks of 256 to 1024
// entries were within 5% of each other, this pair the fastest. Where writers
// times tiles is large, blocks shrink to 32 entries and then tiles grow, so
// that the open blocks never hold room for more than 4M entries (48 MiB).
constexpr std::uint64_t kTileSubpixels = 32768;
constexpr std::uint32_t kBlockEntries = 512;
constexpr std::uint32_t kMinBlockEntries = 32;
constexpr std::uint64_t kMaxOpenEntries = 1ull << 22;
constexpr std::uint64_t kEntryBytes = sizeof(std::uint64_t) + sizeof(std::uint32_t);
constexpr std::uint64_t kBlockBytes = 3 * sizeof(std::uint32_t);  // tileOf_, fillOf_, byTile_

std::uint64_t blocksFor(const TileLayout& layout, int writers, std::uint64_t entries) {
  return (entries + layout.blockEntries - 1) / layout.blockEntries +
         static_cast<std::uint64_t>(writers) * layout.tileCount;
}

}  // namespace

TileLayout planTiles(int widthSub, int heightSub, int level, int writers) {
  const std::uint64_t width = static_cast<std::uint64_t>(widthSub);
  const std::uint64_t height = static_cast<std::uint64_t>(heightSub);
  const std::uint64_t l = static_cast<std::uint64_t>(level);
  const std::uint64_t writerCount = static_cast<std::uint64_t>(std::max(writers, 1));
  TileLayout layout;
  layout.subpixels = width * height;
  layout.rowsPerTile = l * std::max<std::uint64_t>(1, kTileSubpixels / (l * width));
  layout.blockEntries = kBlockEntries;
  auto tiles = [&] { return (height + layout.rowsPerTile - 1) / layout.rowsPerTile; };
  while (writerCount * tiles() * layout.blockEntries > kMaxOpenEntries &&
         layout.rowsPerTile < height) {
    if (layout.blockEntries > kMinBlockEntries)
      layout.blockEntries /= 2;
    else
      layout.rowsPerTile *= 2;
  }
  layout.rowsPerTile = std::min(layout.rowsPerTile, height);  // height is a multiple of l
  layout.subpixelsPerTile = layout.rowsPerTile * width;
  layout.tileCount = tiles();
  return layout;
}

std::uint64_t TileBins::bytesFor(const TileLayout& layout, int writers, std::uint64_t entries) {
  const std::uint64_t blocks = blocksFor(layout, writers, entries);
  return blocks * (layout.blockEntries * kEntryBytes + kBlockBytes) +
         (layout.tileCount + 1) * sizeof(std::uint64_t) +
         static_cast<std::uint64_t>(writers) * layout.tileCount * sizeof(Writer::OpenBlock);
}

void TileBins::prepare(const TileLayout& layout, int writers, std::uint64_t entries) {
  layout_ = layout;
  blockCapacity_ = blocksFor(layout, writers, entries);
  if (blockCapacity_ >= kNoBlock)
    throw OutOfMemoryError("the tile bins would need " + std::to_string(blockCapacity_) +
                           " blocks, more than their 32-bit numbers can name");
  keys_.reserve(blockCapacity_ * layout.blockEntries, "the tile bins");
  locals_.reserve(blockCapacity_ * layout.blockEntries, "the tile bins");
  tileOf_.reserve(blockCapacity_, "the tile bins");
  fillOf_.reserve(blockCapacity_, "the tile bins");
  byTile_.reserve(blockCapacity_, "the tile bins");
  tileStart_.reserve(layout.tileCount + 1, "the tile bins");
  writers_.resize(static_cast<std::size_t>(writers));
  for (Writer& writer : writers_) {
    writer.bins_ = this;
    writer.subpixelsPerTile_ = layout.subpixelsPerTile;
    writer.blockEntries_ = layout.blockEntries;
    writer.open_.assign(layout.tileCount, {kNoBlock, layout.blockEntries});
  }
  blocksTaken_ = 0;
}

TileBins::Writer::OpenBlock TileBins::takeBlock(std::uint64_t tile, std::uint32_t full) {
  if (full != kNoBlock) fillOf_[full] = layout_.blockEntries;
  const std::uint64_t block = blocksTaken_.fetch_add(1, std::memory_order_relaxed);
  // Unreachable while the capacity bound holds; an error beats writing past the arena.
  if (block >= blockCapacity_) throw Error("internal error: the tile bins ran out of blocks");
  tileOf_[block] = static_cast<std::uint32_t>(tile);
  return {static_cast<std::uint32_t>(block), 0};
}

void TileBins::seal() {
  for (Writer& writer : writers_)
    for (Writer::OpenBlock& open : writer.open_)
      if (open.block != kNoBlock) {
        fillOf_[open.block] = open.fill;
        open = {kNoBlock, layout_.blockEntries};
      }
  // Counting sort of the blocks by tile; tileStart_[t] ends as tile t's first.
  const std::uint64_t blocks = blocksTaken_;
  const std::uint64_t tiles = layout_.tileCount;
  std::fill(tileStart_.data(), tileStart_.data() + tiles + 1, 0);
  for (std::uint64_t block = 0; block < blocks; ++block) ++tileStart_[tileOf_[block] + 1];
  for (std::uint64_t tile = 0; tile < tiles; ++tile) tileStart_[tile + 1] += tileStart_[tile];
  for (std::uint64_t block = 0; block < blocks; ++block)
    byTile_[tileStart_[tileOf_[block]]++] = static_cast<std::uint32_t>(block);
  // Each start has moved to the next tile's: shift them back.
  for (std::uint64_t tile = tiles; tile > 0; --tile) tileStart_[tile] = tileStart_[tile - 1];
  tileStart_[0] = 0;
}

void TileBins::reduceInto(std::uint64_t tile, std::uint64_t* tileKeys) const {
  const std::uint64_t entries = layout_.blockEntries;
  for (std::uint64_t i = tileStart_[tile]; i < tileStart_[tile + 1]; ++i) {
    const std::uint64_t block = byTile_[i];
    const std::uint64_t* keys = keys_.data() + block * entries;
    const std::uint32_t* locals = locals_.data() + block * entries;
    const std::uint32_t fill = fillOf_[block];
    for (std::uint32_t e = 0; e < fill; ++e) {
      std::uint64_t& slot = tileKeys[locals[e]];
      slot = std::min(slot, keys[e]);
    }
  }
}

}  // namespace pbvr::detail
