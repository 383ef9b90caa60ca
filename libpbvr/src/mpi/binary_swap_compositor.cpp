// pbvr: binary-swap and radix-k compositing over the touched tiles, then
// direct send.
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
//
// Radix-k (Peterka et al. 2009, IceT's default) is the same with groups of k
// ranks a round instead of pairs: the rank count is factored into rounds of
// at most k (a prime factor past k makes one round of its own), and in each
// round a rank splits its range in as many parts as its group has members,
// keeps the part of its own digit and exchanges the others with the members
// (k - 1 messages a round, log_k(P) rounds), so no rank is folded away.
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "compositors.hpp"
#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi::detail {
namespace {

constexpr int kCountTag = 2;
constexpr int kTilesTag = 3;

/// The touched tiles of [first, last) as (index, the tile's keys: appendPart).
void packTiles(const KeyFrame& keys, std::uint64_t first, std::uint64_t last,
               std::vector<std::uint64_t>& out) {
  out.clear();
  for (std::uint64_t tile = first; tile < last; ++tile) {
    if (keys.touched[tile] == 0) continue;
    const std::size_t header = out.size();
    out.push_back(tile);
    if (appendPart(keys, tileRect(keys, tile), out)) out[header] |= kPackedTile;
  }
}

/// Min-merges packTiles' message into `keys`, checking that each tile lies
/// in [first, last) (where this rank expects the partner's tiles).
void mergeTiles(KeyFrame& keys, const std::vector<std::uint64_t>& in, std::uint64_t first,
                std::uint64_t last, int peer) {
  const auto stride = static_cast<std::int64_t>(keys.widthSub());
  for (std::size_t at = 0; at < in.size();) {
    const bool packed = (in[at] & kPackedTile) != 0;
    const std::uint64_t tile = in[at++] & ~kPackedTile;
    const SubpixelRect rect = tile >= first && tile < last ? tileRect(keys, tile) : SubpixelRect{};
    if (!rect.empty())
      at = mergePart(in, at, packed, rect, keys.keys.data() + rect.y0 * stride + rect.x0, stride);
    if (rect.empty() || at == kBadPart)
      throw MpiError("a binary-swap message from rank " + std::to_string(peer) +
                     " holds a tile outside the range this rank merges (ranks disagree on the "
                     "frame)");
    keys.touched[tile] = 1;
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

/// The rounds' group sizes: factors of `ranks`, each at most `k` where a
/// divisor that small exists, largest first.
std::vector<int> radixRounds(int ranks, int k) {
  std::vector<int> rounds;
  while (ranks > 1) {
    int factor = 0;
    for (int d = std::min(k, ranks); d >= 2 && factor == 0; --d)
      if (ranks % d == 0) factor = d;
    if (factor == 0) {  // no divisor up to k: the smallest prime factor
      factor = k + 1;
      while (ranks % factor != 0) ++factor;
    }
    rounds.push_back(factor);
    ranks /= factor;
  }
  return rounds;
}

/// Part `j` of `parts` of [first, last).
std::uint64_t partStart(std::uint64_t first, std::uint64_t last, int j, int parts) {
  return first + (last - first) * static_cast<std::uint64_t>(j) / static_cast<std::uint64_t>(parts);
}

}  // namespace

std::uint64_t compositeRadixK(MPI_Comm comm, int rank, KeyFrame& keys,
                              const std::vector<SubpixelRect>& rects, int k, std::uint64_t chunk,
                              CompositeBuffers& buffers, std::vector<std::uint64_t>& own) {
  const auto ranks = static_cast<int>(rects.size());
  const std::uint64_t tiles = keys.touched.size();
  buffers.outgoing.resize(1);
  buffers.incoming.resize(1);
  std::vector<std::uint64_t>& out = buffers.outgoing[0];
  std::vector<std::uint64_t>& in = buffers.incoming[0];
  std::uint64_t sent = 0, first = 0, last = tiles;
  int stride = 1;
  for (const int group : radixRounds(ranks, k)) {
    const int digit = (rank / stride) % group;
    const int base = rank - digit * stride;
    const std::uint64_t keepFirst = partStart(first, last, digit, group);
    const std::uint64_t keepLast = partStart(first, last, digit + 1, group);
    // Shift o: send to the member o digits up, receive from the one o down,
    // so that every pair meets in the same step.
    for (int o = 1; o < group; ++o) {
      const int to = (digit + o) % group, from = (digit - o + group) % group;
      packTiles(keys, partStart(first, last, to, group), partStart(first, last, to + 1, group),
                out);
      exchange(comm, out, base + to * stride, in, base + from * stride, chunk);
      sent += out.size();
      mergeTiles(keys, in, keepFirst, keepLast, base + from * stride);
    }
    first = keepFirst;
    last = keepLast;
    stride *= group;
  }
  for (std::uint64_t tile = 0; tile < tiles; ++tile)
    if (tile < first || tile >= last) keys.touched[tile] = 0;
  return sent + compositeSparse(comm, rank, keys, rects, chunk, buffers, own);
}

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
