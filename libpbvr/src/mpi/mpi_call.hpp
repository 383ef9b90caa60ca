// pbvr: MPI calls that throw pbvr::mpi::MpiError instead of returning codes,
// and point-to-point transfers of any length.
//
// MPI-3's counts are int: a buffer of 2^31 elements or more is sent as
// several messages of at most kMaxChunk elements each, which a receiver of
// the same length posts in the same order (MPI keeps the order of messages
// between two ranks with the same tag).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace pbvr::mpi::detail {

/// At most this many elements per MPI call (2^30: far from int's limit).
inline constexpr std::uint64_t kMaxChunk = 1ull << 30;

/// Throws MpiError naming `what` and MPI's message unless `code` is MPI_SUCCESS.
void check(int code, const char* what);

/// Posts the sends (or receives) of `count` elements at `data` in chunks of
/// at most `chunk` elements, appending their requests.
void sendChunked(const void* data, std::uint64_t count, MPI_Datatype type, int peer, int tag,
                 MPI_Comm comm, std::uint64_t chunk, std::vector<MPI_Request>& requests);
void receiveChunked(void* data, std::uint64_t count, MPI_Datatype type, int peer, int tag,
                    MPI_Comm comm, std::uint64_t chunk, std::vector<MPI_Request>& requests);
/// Waits for all of `requests` and empties it.
void waitAll(std::vector<MPI_Request>& requests);

}  // namespace pbvr::mpi::detail
