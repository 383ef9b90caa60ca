// pbvr: cutting one mesh into the parts that MPI ranks render, for a mesh
// read from one file (a solver brings its own partition instead).
//
// Every method is deterministic: the same mesh and part count give the same
// owners on every rank and every run, so ranks may compute them themselves
// (the tools compute them on rank 0 and broadcast them, which also holds for
// METIS builds that differ between hosts).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pbvr/mesh.hpp"

namespace pbvr::mpi {

enum class Partition {
  /// Consecutive cells: part k holds cells [k * n / parts, (k + 1) * n / parts).
  Contiguous,
  /// Cell c in part c % parts: every part's cells cover the whole mesh.
  Scattered,
  /// A hash of the cell id (splitmix64) modulo parts.
  Random,
  /// Recursive coordinate bisection of the cell centroids: the longest axis
  /// of the set's centroid box is cut where the two sides get cells in
  /// proportion to their part counts, until each set is one part.
  Rcb,
  /// METIS_PartMeshDual (k-way, the dual graph of cells sharing a face);
  /// BackendUnavailableError when this build has no METIS.
  Metis,
};
const char* partitionName(Partition partition);
/// "contiguous", "scattered", "random", "rcb", "metis"; InvalidArgumentError otherwise.
Partition parsePartition(const std::string& name);
/// True when this build links METIS (Debian: libmetis-dev).
bool metisCompiledIn();

/// The part (0 .. parts - 1) of each cell. InvalidArgumentError for parts < 1.
std::vector<int> partitionCells(const TetMesh& mesh, int parts, Partition partition);

/// The cells of `part` as a mesh of their own (points renumbered in order of
/// first use, the coordinates and every field copied bit for bit), and their
/// ids in `mesh` (ascending) in `cellIds`.
TetMesh extractPart(const TetMesh& mesh, const std::vector<int>& owner, int part,
                    std::vector<std::int64_t>& cellIds);

}  // namespace pbvr::mpi
