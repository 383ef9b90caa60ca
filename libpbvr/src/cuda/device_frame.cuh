// pbvr: the frame's state on the device that several kernels share: the
// totals' layout, the slot counter of the counts, the screen tiles' marks.
#pragma once

#include <bit>
#include <cstdint>

#include "core/hd.hpp"

namespace pbvr::detail {

// Screen tiles of 32 x 32 subpixels record whether a particle landed in
// them this frame, so that superimpose reads (and empties) only those.
constexpr int kTileShift = 5;

// The frame's totals on the device, handed to the host in one piece:
// generated, emitted, projected and culled; two pairs of count words (the
// slot counter, SlotCounter, and whether it overflowed), which stay while the
// counts do; the bound sum (high, low words), which stays while the bounds
// do; the number of live cells, which stays while the means do.
constexpr int kGenerated = 0, kEmitted = 1, kProjected = 2, kCulled = 3, kCountWords = 4,
              kBoundSum = 8, kLiveCount = 10, kTotals = 11;
// Counts drawn anew use the other pair of count words than the counts before,
// which the frame before emptied: every frame's superimpose empties the
// generate counters and the pair not in use, so that no frame needs a
// memset of its own.
constexpr int kSlots = 0, kCountsOverflowed = 1;
__host__ __device__ constexpr int countWords(int pair) {
  return kCountWords + 2 * pair;
}

/// The counts laid out as they are drawn, with no scan: the warps' cells
/// that drew candidates take the next slots and the next range of
/// candidates together, in one 64-bit atomicAdd on a counter that holds the
/// slots in its high bits and the candidates in its low `candidateBits`. So
/// the slots' first candidates (offsets) rise with the slot: they are the
/// prefix sum generation searches.
struct SlotCounter {
  int candidateBits;
  /// What the slots of a mesh of `cells` leave for the candidates (44 bits
  /// for 600,000 cells, 37 for 100 million).
  static SlotCounter forCells(std::int64_t cells) {
    return {64 - static_cast<int>(std::bit_width(static_cast<std::uint64_t>(cells) + 1))};
  }
  PBVR_HD std::uint64_t candidateMask() const { return (std::uint64_t{1} << candidateBits) - 1; }
  PBVR_HD std::uint64_t candidates(std::uint64_t counter) const {
    return counter & candidateMask();
  }
  PBVR_HD std::int64_t slots(std::uint64_t counter) const {
    return static_cast<std::int64_t>(counter >> candidateBits);
  }
  PBVR_HD std::uint64_t add(unsigned slots, std::uint64_t candidates) const {
    return (static_cast<std::uint64_t>(slots) << candidateBits) + candidates;
  }
};

/// Which screen tiles hold a particle: those whose stamp is this frame's.
/// Stamps, not flags, so that no pass has to clear them.
struct TileMarks {
  std::uint32_t* stamps;
  std::uint32_t stamp;
  int tilesX;
};

}  // namespace pbvr::detail
