// pbvr: the ways of taking the per-subpixel minimum of the ranks' keys.
//
// Both leave in `own` the minima over all ranks of the keys of rects[rank]
// (row-major over it) and return the keys this rank sent to others.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "key_rects.hpp"
#include "pbvr/keys.hpp"

namespace pbvr::mpi::detail {

/// Memory kept from frame to frame.
struct CompositeBuffers {
  std::vector<std::uint64_t> send, round;
  std::vector<std::vector<std::uint64_t>> outgoing, incoming;
  // compositeIceT's: its context (made on first use) and image.
  std::shared_ptr<void> icet;
  std::vector<std::uint32_t> icetColour;
  std::vector<float> icetDepth;
};

/// MPI_Reduce_scatter_block(MPI_MIN, MPI_UINT64_T) over every rank's rect,
/// each packed into a block of the largest rect's size (padded with empty
/// keys), in rounds of at most `chunk` keys a block. The rects must not
/// overlap.
std::uint64_t compositeDense(MPI_Comm comm, int rank, const KeyFrame& keys,
                             const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                             CompositeBuffers& buffers, std::vector<std::uint64_t>& own);

/// Direct send: the keys of each touched tile, clipped to each rank's rect,
/// go to that rank (after one MPI_Alltoall of the lengths), in messages of
/// at most `chunk` words; the owner takes the minima. Rects may overlap.
std::uint64_t compositeSparse(MPI_Comm comm, int rank, const KeyFrame& keys,
                              const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                              CompositeBuffers& buffers, std::vector<std::uint64_t>& own);

/// Binary swap over the touched tiles (folding the ranks past the largest
/// power of two first), then direct send of each tile's final keys to the
/// owners (compositeSparse). Rewrites `keys` (the frame's scratch). Rects may
/// overlap.
std::uint64_t compositeBinarySwap(MPI_Comm comm, int rank, KeyFrame& keys,
                                  const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                                  CompositeBuffers& buffers, std::vector<std::uint64_t>& own);

/// Radix-k over the touched tiles: rounds of groups of at most `k` ranks
/// (the rank count factored; a prime factor past k is a round of its own),
/// each rank keeping one part of its range a round, then direct send to the
/// owners. Rewrites `keys`. Rects may overlap.
std::uint64_t compositeRadixK(MPI_Comm comm, int rank, KeyFrame& keys,
                              const std::vector<SubpixelRect>& rects, int k, std::uint64_t chunk,
                              CompositeBuffers& buffers, std::vector<std::uint64_t>& own);

/// IceT (built with PBVR_HAVE_ICET only; icet_compositor.cpp says how the
/// keys map to its z-buffer image): the regions as tiles, each displayed by
/// its rank. Returns IceT's bytes sent / 8. Rects must not overlap.
std::uint64_t compositeIceT(MPI_Comm comm, int rank, const KeyFrame& keys,
                            const std::vector<SubpixelRect>& rects, CompositeBuffers& buffers,
                            std::vector<std::uint64_t>& own);

/// Radix-k's group size (IceT's default radix is 8; 4 keeps a round's
/// messages few on the small rank counts measured here).
inline constexpr int kRadixK = 4;

}  // namespace pbvr::mpi::detail
