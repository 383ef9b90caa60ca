#include "mpi_call.hpp"

#include <algorithm>
#include <string>

#include "pbvr/mpi.hpp"

namespace pbvr::mpi::detail {
namespace {

int typeSize(MPI_Datatype type) {
  int size = 0;
  check(MPI_Type_size(type, &size), "MPI_Type_size");
  return size;
}

}  // namespace

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char message[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(code, message, &length) != MPI_SUCCESS) length = 0;
  throw MpiError(std::string(what) + " failed: " + std::string(message, length));
}

void sendChunked(const void* data, std::uint64_t count, MPI_Datatype type, int peer, int tag,
                 MPI_Comm comm, std::uint64_t chunk, std::vector<MPI_Request>& requests) {
  const auto bytes = static_cast<std::uint64_t>(typeSize(type));
  for (std::uint64_t begin = 0; begin < count; begin += chunk) {
    const auto n = static_cast<int>(std::min(chunk, count - begin));
    requests.push_back(MPI_REQUEST_NULL);
    check(MPI_Isend(static_cast<const char*>(data) + begin * bytes, n, type, peer, tag, comm,
                    &requests.back()),
          "MPI_Isend");
  }
}

void receiveChunked(void* data, std::uint64_t count, MPI_Datatype type, int peer, int tag,
                    MPI_Comm comm, std::uint64_t chunk, std::vector<MPI_Request>& requests) {
  const auto bytes = static_cast<std::uint64_t>(typeSize(type));
  for (std::uint64_t begin = 0; begin < count; begin += chunk) {
    const auto n = static_cast<int>(std::min(chunk, count - begin));
    requests.push_back(MPI_REQUEST_NULL);
    check(MPI_Irecv(static_cast<char*>(data) + begin * bytes, n, type, peer, tag, comm,
                    &requests.back()),
          "MPI_Irecv");
  }
}

void waitAll(std::vector<MPI_Request>& requests) {
  const int code =
      MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  requests.clear();
  check(code, "MPI_Waitall");
}

}  // namespace pbvr::mpi::detail

namespace pbvr::mpi {

bool failedOnAnyRank(MPI_Comm comm, bool failedHere) {
  int mine = failedHere ? 1 : 0, any = 0;
  detail::check(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
  return any != 0;
}

}  // namespace pbvr::mpi
