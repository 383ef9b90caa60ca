// pbvr: the frame's state on the device that several kernels share: the
// totals' layout (with the count words of SlotCounter) and the screen
// tiles' marks.
#pragma once

#include <cstdint>

#include "core/slot_counter.hpp"

namespace pbvr::detail {

// Screen tiles of 32 x 32 subpixels record whether a particle landed in
// them this frame, so that superimpose reads (and empties) only those.
constexpr int kTileShift = 5;

// The frame's totals on the device, handed to the host in one piece:
// generated, emitted, projected and culled; the generate steps taken past
// the first of each block (generateKernel); two pairs of count words (the
// slot counter, SlotCounter, and whether it overflowed), which stay while the
// counts do; the bound sum (high, low words), which stays while the bounds
// do; the number of live cells, which stays while the means do.
constexpr int kGenerated = 0, kEmitted = 1, kProjected = 2, kCulled = 3, kStepsTaken = 4,
              kCountWords = 5, kBoundSum = 9, kLiveCount = 11, kTotals = 12;
// Counts drawn anew use the other pair of count words than the counts before,
// which the frame before emptied: every frame's superimpose empties the
// generate counters and the pair not in use, so that no frame needs a
// memset of its own.
constexpr int kSlots = 0, kCountsOverflowed = 1;
__host__ __device__ constexpr int countWords(int pair) {
  return kCountWords + 2 * pair;
}

/// Which screen tiles hold a particle: those whose stamp is this frame's.
/// Stamps, not flags, so that no pass has to clear them.
struct TileMarks {
  std::uint32_t* stamps;
  std::uint32_t stamp;
  int tilesX;
};

}  // namespace pbvr::detail
