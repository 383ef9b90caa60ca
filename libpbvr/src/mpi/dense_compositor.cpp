// pbvr: dense compositing, one MPI_Reduce_scatter_block with MPI_MIN.
#include <algorithm>

#include "compositors.hpp"
#include "mpi_call.hpp"

namespace pbvr::mpi::detail {

std::uint64_t compositeDense(MPI_Comm comm, int rank, const KeyFrame& keys,
                             const std::vector<SubpixelRect>& rects, std::uint64_t chunk,
                             CompositeBuffers& buffers, std::vector<std::uint64_t>& own) {
  const auto ranks = rects.size();
  std::uint64_t block = 0;
  for (const SubpixelRect& rect : rects) block = std::max(block, rect.count());
  own.assign(rects[static_cast<std::size_t>(rank)].count(), kEmptySubpixelKey);
  if (block == 0) return 0;
  // Rank r's keys first in the buffer: what the reduce-scatter hands rank r.
  std::vector<std::uint64_t>& send = buffers.send;
  send.clear();
  send.reserve(ranks * block);
  for (const SubpixelRect& rect : rects) {
    appendRect(keys, rect, send);
    send.resize(send.size() + block - rect.count(), kEmptySubpixelKey);
  }
  std::vector<std::uint64_t> received(block);
  for (std::uint64_t offset = 0; offset < block; offset += chunk) {
    const std::uint64_t n = std::min(chunk, block - offset);
    const std::uint64_t* source = send.data();
    if (n < block) {  // a round of a block past `chunk`: its part of each rank's block
      buffers.round.resize(ranks * n);
      for (std::size_t r = 0; r < ranks; ++r)
        std::copy_n(send.data() + r * block + offset, n, buffers.round.data() + r * n);
      source = buffers.round.data();
    }
    check(MPI_Reduce_scatter_block(source, received.data() + offset, static_cast<int>(n),
                                   MPI_UINT64_T, MPI_MIN, comm),
          "MPI_Reduce_scatter_block");
  }
  std::copy_n(received.begin(), own.size(), own.begin());
  return (ranks - 1) * block;
}

}  // namespace pbvr::mpi::detail
