// pbvr: binary-swap compositing over the touched tiles, then direct send.
//
// The ranks beyond the largest power of two P first fold their touched tiles
// into rank - P. Then, in log2(P) rounds, each of the P ranks halves the
// range of tile indices it is responsible for with the partner rank ^ bit:
// it sends the touched tiles of the half it gives away and min-merges the
// partner's touched tiles of the half it keeps. After the rounds every tile
// has one rank holding its final minima, which sends it to the owners of the
// display regions (compositeSparse). A rank sends each of its touched tiles
// at most once per round, and a round's tiles are only those touched by the
// ranks merged so far: a corner of the screen costs a corner's keys.
#include <mpi.h>

#include <cstddef>
#include <string>

#include "compositors.hpp"
#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi::detail {
namespace {

constexpr int kCountTag = 2;
constexpr int kTilesTag = 3;

/// The touched tiles of [first, last) as (index, the tile's keys row by row).
void packTiles(const KeyFrame& keys, std::uint64_t first, std::uint64_t last,
               std::vector<std::uint64_t>& out) {
  out.clear();
  for (std::uint64_t tile = first; tile < last; ++tile) {
    if (keys.touched[tile] == 0) continue;
    out.push_back(tile);
    appendRect(keys, tileRect(keys, tile), out);
  }
}

/// Min-merges packTiles' message into `keys`, checking that each tile lies
/// in [first, last) (where this rank expects the partner's tiles).
void mergeTiles(KeyFrame& keys, const std::vector<std::uint64_t>& in, std::uint64_t first,
                std::uint64_t last, int peer) {
  const auto stride = static_cast<std::int64_t>(keys.widthSub());
  for (std::size_t at = 0; at < in.size();) {
    const std::uint64_t tile = in[at++];
    const SubpixelRect rect = tile >= first && tile < last ? tileRect(keys, tile) : SubpixelRect{};
    if (rect.empty() || at + rect.count() > in.size())
      throw MpiError("a binary-swap message from rank " + std::to_string(peer) +
                     " holds a tile outside the range this rank merges (ranks disagree on the "
                     "frame)");
    minBlock(keys.keys.data() + rect.y0 * stride + rect.x0, stride, in.data() + at, rect.width(),
             rect.width(), rect.height());
    keys.touched[tile] = 1;
    at += rect.count();
  }
}

/// Sends `out` to `sendTo` and receives into `in` from `receiveFrom` (either
/// may be MPI_PROC_NULL): lengths first, then chunked keys.
void exchange(MPI_Comm comm, const std::vector<std::uint64_t>& out, int sendTo,
              std::vector<std::uint64_t>& in, int receiveFrom, std::uint64_t chunk) {
  std::uint64_t outCount = out.size(), inCount = 0;
  check(MPI_Sendrecv(&outCount, 1, MPI_UINT64_T, sendTo, kCountTag, &inCount, 1, MPI_UINT64_T,
                     receiveFrom, kCountTag, comm, MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
  in.resize(receiveFrom == MPI_PROC_NULL ? 0 : inCount);
  std::vector<MPI_Request> requests;
  if (!in.empty())
    receiveChunked(in.data(), in.size(), MPI_UINT64_T, receiveFrom, kTilesTag, comm, chunk,
                   requests);
  if (sendTo != MPI_PROC_NULL && !out.empty())
    sendChunked(out.data(), out.size(), MPI_UINT64_T, sendTo, kTilesTag, comm, chunk, requests);
  waitAll(requests);
}

}  // namespace

std::uint64_t compositeBinarySwap(MPI_Comm comm, int rank, KeyFrame& keys,
                                  const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                                  CompositeBuffers& buffers, std::vector<std::uint64_t>& own) {
  const auto ranks = static_cast<int>(rects.size());
  int power = 1;
  while (power * 2 <= ranks) power *= 2;
  const std::uint64_t tiles = keys.touched.size();
  buffers.outgoing.resize(1);
  buffers.incoming.resize(1);
  std::vector<std::uint64_t>& out = buffers.outgoing[0];
  std::vector<std::uint64_t>& in = buffers.incoming[0];
  std::uint64_t sent = 0;

  // The fold: ranks [power, ranks) hand everything to rank - power.
  if (rank >= power) {
    packTiles(keys, 0, tiles, out);
    exchange(comm, out, rank - power, in, MPI_PROC_NULL, chunk);
    sent += out.size();
  } else if (rank + power < ranks) {
    out.clear();
    exchange(comm, out, MPI_PROC_NULL, in, rank + power, chunk);
    mergeTiles(keys, in, 0, tiles, rank + power);
  }

  // The rounds, over tile indices [first, last).
  std::uint64_t first = 0, last = rank < power ? tiles : 0;
  if (rank < power) {
    for (int bit = 1; bit < power; bit *= 2) {
      const int partner = rank ^ bit;
      const std::uint64_t middle = first + (last - first) / 2;
      const bool lower = (rank & bit) == 0;
      const std::uint64_t keepFirst = lower ? first : middle, keepLast = lower ? middle : last;
      const std::uint64_t giveFirst = lower ? middle : first, giveLast = lower ? last : middle;
      packTiles(keys, giveFirst, giveLast, out);
      exchange(comm, out, partner, in, partner, chunk);
      sent += out.size();
      mergeTiles(keys, in, keepFirst, keepLast, partner);
      first = keepFirst;
      last = keepLast;
    }
  }

  // Each tile's final keys are on one rank now: it sends them to the regions'
  // owners. `keys` is this frame's scratch from here on (renderKeys rewrites
  // it whole next frame).
  for (std::uint64_t tile = 0; tile < tiles; ++tile)
    if (tile < first || tile >= last) keys.touched[tile] = 0;
  return sent + compositeSparse(comm, rank, keys, rects, chunk, buffers, own);
}

}  // namespace pbvr::mpi::detail
