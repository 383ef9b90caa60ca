// pbvr MPI tests: cutting a mesh into ranks' parts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pbvr/mesh.hpp"

namespace pbvr::mpitest {

enum class Partition { Contiguous, Random, Metis };
const char* partitionName(Partition partition);

/// The rank of each cell: contiguous blocks, a hash of the cell id, or
/// METIS's k-way partition of the dual graph (rank 0 computes it; callers
/// broadcast it).
std::vector<int> partitionCells(const TetMesh& mesh, int ranks, Partition partition);

/// The cells of `rank` as a mesh of their own (points renumbered, the
/// coordinates and fields copied bit for bit), and their global ids.
TetMesh extractPart(const TetMesh& mesh, const std::vector<int>& owner, int rank,
                    std::vector<std::int64_t>& cellIds);

}  // namespace pbvr::mpitest
