// pbvr: sparse compositing, the touched tiles sent straight to their owners.
#include <algorithm>
#include <cstddef>
#include <string>

#include "compositors.hpp"
#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi::detail {
namespace {

constexpr int kKeysTag = 1;
}  // namespace

std::uint64_t compositeSparse(MPI_Comm comm, int rank, const KeyFrame& keys,
                              const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                              CompositeBuffers& buffers, std::vector<std::uint64_t>& own) {
  const auto ranks = static_cast<int>(rects.size());
  const SubpixelRect& ownRect = rects[static_cast<std::size_t>(rank)];
  own.assign(ownRect.count(), kEmptySubpixelKey);
  const auto stride = static_cast<std::int64_t>(keys.widthSub());
  buffers.outgoing.resize(static_cast<std::size_t>(ranks));
  buffers.incoming.resize(static_cast<std::size_t>(ranks));
  for (auto& message : buffers.outgoing) message.clear();
  // A message is, per tile: its index, then its keys inside the receiver's
  // rect (the receiver knows both rectangles' shapes), row after row or
  // packed (appendPart).
  for (std::uint64_t tile = 0; tile < keys.touched.size(); ++tile) {
    if (keys.touched[tile] == 0) continue;
    const SubpixelRect rect = tileRect(keys, tile);
    for (int peer = 0; peer < ranks; ++peer) {
      const SubpixelRect part = intersect(rect, rects[static_cast<std::size_t>(peer)]);
      if (part.empty()) continue;
      if (peer == rank) {
        mergeInto(own, ownRect, part, keys.keys.data() + part.y0 * stride + part.x0, stride);
        continue;
      }
      std::vector<std::uint64_t>& message = buffers.outgoing[static_cast<std::size_t>(peer)];
      const std::size_t header = message.size();
      message.push_back(tile);
      if (appendPart(keys, part, message)) message[header] |= kPackedTile;
    }
  }
  std::vector<std::uint64_t> sendCounts(static_cast<std::size_t>(ranks));
  std::vector<std::uint64_t> receiveCounts(static_cast<std::size_t>(ranks));
  std::uint64_t sent = 0;
  for (int peer = 0; peer < ranks; ++peer) {
    sendCounts[static_cast<std::size_t>(peer)] =
        buffers.outgoing[static_cast<std::size_t>(peer)].size();
    sent += sendCounts[static_cast<std::size_t>(peer)];
  }
  check(
      MPI_Alltoall(sendCounts.data(), 1, MPI_UINT64_T, receiveCounts.data(), 1, MPI_UINT64_T, comm),
      "MPI_Alltoall");
  std::vector<MPI_Request> requests;
  for (int peer = 0; peer < ranks; ++peer) {
    std::vector<std::uint64_t>& in = buffers.incoming[static_cast<std::size_t>(peer)];
    in.resize(receiveCounts[static_cast<std::size_t>(peer)]);
    if (!in.empty())
      receiveChunked(in.data(), in.size(), MPI_UINT64_T, peer, kKeysTag, comm, chunk, requests);
  }
  for (int peer = 0; peer < ranks; ++peer) {
    const std::vector<std::uint64_t>& out = buffers.outgoing[static_cast<std::size_t>(peer)];
    if (!out.empty())
      sendChunked(out.data(), out.size(), MPI_UINT64_T, peer, kKeysTag, comm, chunk, requests);
  }
  waitAll(requests);
  for (int peer = 0; peer < ranks; ++peer) {
    const std::vector<std::uint64_t>& in = buffers.incoming[static_cast<std::size_t>(peer)];
    const auto mismatch = [&] {
      return MpiError("a sparse compositing message from rank " + std::to_string(peer) +
                      " does not match this rank's region (ranks disagree on the layout)");
    };
    for (std::size_t at = 0; at < in.size();) {
      const bool packed = (in[at] & kPackedTile) != 0;
      const std::uint64_t tile = in[at] & ~kPackedTile;
      if (tile >= keys.touched.size()) throw mismatch();
      const SubpixelRect part = intersect(tileRect(keys, tile), ownRect);
      ++at;
      if (part.empty()) throw mismatch();
      at = mergePart(in, at, packed, part,
                     own.data() + (part.y0 - ownRect.y0) * ownRect.width() + (part.x0 - ownRect.x0),
                     ownRect.width());
      if (at == kBadPart) throw mismatch();
    }
  }
  return sent;
}

}  // namespace pbvr::mpi::detail
