// pbvr: one 64-bit counter for the slots and the candidates of a frame's
// counts, so that a single atomicAdd reserves both (CUDA count kernel).
#pragma once

#include <bit>
#include <cstdint>

#include "core/hd.hpp"

namespace pbvr::detail {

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
  /// Whether adding `candidates` to a counter that held `before` carried out
  /// of the candidates' bits, corrupting the slots.
  PBVR_HD bool carried(std::uint64_t before, std::uint64_t candidates) const {
    return this->candidates(before) + candidates > candidateMask();
  }
};

}  // namespace pbvr::detail
