// pbvr: one partition for every rank, computed once.
#include <algorithm>
#include <string>
#include <vector>

#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi {

std::vector<int> partitionOnRoot(MPI_Comm comm, const TetMesh& mesh, Partition partition,
                                 int root) {
  int rank = 0, ranks = 1;
  detail::check(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  detail::check(MPI_Comm_size(comm, &ranks), "MPI_Comm_size");
  std::vector<int> owner;
  // The root's failure travels with a length of -1, then its message, so
  // that no rank waits for owners that never come.
  std::string failure;
  if (rank == root) {
    try {
      owner = partitionCells(mesh, ranks, partition);
    } catch (const std::exception& error) {
      failure = error.what();
    }
  }
  long long header[2] = {failure.empty() ? static_cast<long long>(owner.size()) : -1,
                         static_cast<long long>(failure.size())};
  detail::check(MPI_Bcast(header, 2, MPI_LONG_LONG, root, comm), "MPI_Bcast");
  if (header[0] < 0) {
    failure.resize(static_cast<std::size_t>(header[1]));
    detail::check(MPI_Bcast(failure.data(), static_cast<int>(header[1]), MPI_CHAR, root, comm),
                  "MPI_Bcast");
    throw InvalidArgumentError("cannot partition the mesh: " + failure);
  }
  owner.resize(static_cast<std::size_t>(header[0]));
  std::vector<MPI_Request> requests;
  for (std::size_t done = 0; done < owner.size();) {
    const std::size_t count = std::min<std::size_t>(owner.size() - done, detail::kMaxChunk);
    detail::check(MPI_Bcast(owner.data() + done, static_cast<int>(count), MPI_INT, root, comm),
                  "MPI_Bcast");
    done += count;
  }
  return owner;
}

}  // namespace pbvr::mpi
