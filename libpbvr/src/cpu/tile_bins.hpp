// pbvr: screen-space bins for the CPU backend's subpixel minimum.
//
// The key buffer of a 512x512 frame at l = 4 is 32 MiB, far beyond the
// caches, and consecutive particles land on it almost at random: an atomic
// minimum per particle waits for a cache miss each, which was half of the
// generation time on Blunt Fin. Instead, generation appends every projected
// particle's (subpixel, key) to the bin of its tile, a band of whole subpixel
// rows whose keys fit a core's L2 cache; resolving then gives each thread
// whole tiles and min-reduces their bins with plain loads and stores. A
// minimum does not depend on the order of its operands, so the keys are those
// the atomic minima gave.
//
// A bin is a list of blocks of a shared arena. Each writer (one per thread)
// fills its own open block per tile, so generation writes without locks and
// takes one atomic increment per block. Memory is bounded: every block but
// the open ones is full, so the arena needs entries / blockEntries blocks plus
// one open block per writer and tile, and planTiles keeps the open blocks'
// room below kMaxOpenEntries.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "cpu/host_buffer.hpp"

namespace pbvr::detail {

struct TileLayout {
  std::uint64_t subpixels = 0;         // W*l * H*l
  std::uint64_t rowsPerTile = 0;       // subpixel rows, a multiple of l
  std::uint64_t subpixelsPerTile = 0;  // rowsPerTile * W*l
  std::uint64_t tileCount = 0;
  std::uint32_t blockEntries = 0;
};

/// Tiles of about kTileSubpixels keys for `writers` writers.
TileLayout planTiles(int widthSub, int heightSub, int level, int writers);

class TileBins {
 public:
  /// Bytes that prepare(layout, writers, entries) keeps, for memory estimates.
  static std::uint64_t bytesFor(const TileLayout& layout, int writers, std::uint64_t entries);

  /// Empties the bins and makes room for `entries` entries from `writers`
  /// writers; grows the arena when needed (OutOfMemoryError).
  void prepare(const TileLayout& layout, int writers, std::uint64_t entries);

  class Writer {
   public:
    void push(std::uint64_t subpixel, std::uint64_t key) {
      const std::uint64_t tile = subpixel / subpixelsPerTile_;
      OpenBlock& open = open_[tile];
      if (open.fill == blockEntries_) open = bins_->takeBlock(tile, open.block);
      const std::uint64_t slot = std::uint64_t{open.block} * blockEntries_ + open.fill++;
      bins_->keys_[slot] = key;
      bins_->locals_[slot] = static_cast<std::uint32_t>(subpixel - tile * subpixelsPerTile_);
    }

   private:
    friend class TileBins;
    struct OpenBlock {
      std::uint32_t block;
      std::uint32_t fill;  // blockEntries_: no block open
    };
    TileBins* bins_ = nullptr;
    std::uint64_t subpixelsPerTile_ = 1;
    std::uint32_t blockEntries_ = 0;
    std::vector<OpenBlock> open_;  // per tile
  };

  /// Writer `worker`'s state; a writer is used by one thread at a time.
  Writer& writer(int worker) { return writers_[static_cast<std::size_t>(worker)]; }

  /// After the writers are done: closes their open blocks and groups the
  /// blocks by tile.
  void seal();

  /// keys[subpixel] = min(keys[subpixel], key) over the entries of `tile`;
  /// `tileKeys` are the tile's keys (subpixel 0 is the tile's first).
  void reduceInto(std::uint64_t tile, std::uint64_t* tileKeys) const;

  /// After seal(): no particle landed in `tile` this pass.
  bool tileEmpty(std::uint64_t tile) const { return tileStart_[tile] == tileStart_[tile + 1]; }

 private:
  static constexpr std::uint32_t kNoBlock = ~0u;
  Writer::OpenBlock takeBlock(std::uint64_t tile, std::uint32_t full);

  TileLayout layout_;
  std::vector<Writer> writers_;
  std::uint64_t blockCapacity_ = 0;
  std::atomic<std::uint64_t> blocksTaken_{0};
  HostBuffer<std::uint64_t> keys_;       // blockEntries per block
  HostBuffer<std::uint32_t> locals_;     // subpixel within the tile, same slots as keys_
  HostBuffer<std::uint32_t> tileOf_;     // per block
  HostBuffer<std::uint32_t> fillOf_;     // per block
  HostBuffer<std::uint32_t> byTile_;     // block numbers grouped by tile
  HostBuffer<std::uint64_t> tileStart_;  // per tile + 1: its range of byTile_
};

}  // namespace pbvr::detail
