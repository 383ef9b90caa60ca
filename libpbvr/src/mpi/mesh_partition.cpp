// pbvr: cutting one mesh into parts (pbvr/mesh_partition.hpp).
#include "pbvr/mesh_partition.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <unordered_map>

#include "pbvr/error.hpp"

#ifdef PBVR_HAVE_METIS
#include <metis.h>
#endif

namespace pbvr::mpi {
namespace {

using Centroids = std::vector<std::array<double, 3>>;
// count * part / parts without overflow for any 64-bit count.
__extension__ typedef unsigned __int128 Wide;

/// Recursive coordinate bisection of cells[first, last) into `parts` parts
/// numbered from `firstPart`. Ties on the cut coordinate go by cell id, so
/// the cut is the same whatever order nth_element visits them in.
void bisect(const Centroids& centroid, std::vector<std::int64_t>& cells, std::size_t first,
            std::size_t last, int firstPart, int parts, std::vector<int>& owner) {
  if (parts == 1 || last - first <= 1) {
    for (std::size_t k = first; k < last; ++k)
      owner[static_cast<std::size_t>(cells[k])] = firstPart;
    return;
  }
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t k = first; k < last; ++k)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], centroid[static_cast<std::size_t>(cells[k])][d]);
      hi[d] = std::max(hi[d], centroid[static_cast<std::size_t>(cells[k])][d]);
    }
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  const int leftParts = parts / 2;
  // The left side's share of the cells in proportion to its share of parts.
  const std::size_t cut = first + static_cast<std::size_t>(static_cast<Wide>(last - first) *
                                                           static_cast<unsigned>(leftParts) /
                                                           static_cast<unsigned>(parts));
  const auto below = [&](std::int64_t a, std::int64_t b) {
    const double ca = centroid[static_cast<std::size_t>(a)][axis];
    const double cb = centroid[static_cast<std::size_t>(b)][axis];
    return ca < cb || (ca == cb && a < b);
  };
  std::nth_element(cells.begin() + static_cast<std::ptrdiff_t>(first),
                   cells.begin() + static_cast<std::ptrdiff_t>(cut),
                   cells.begin() + static_cast<std::ptrdiff_t>(last), below);
  bisect(centroid, cells, first, cut, firstPart, leftParts, owner);
  bisect(centroid, cells, cut, last, firstPart + leftParts, parts - leftParts, owner);
}

std::vector<int> rcbPartition(const TetMesh& mesh, int parts) {
  const auto cells = static_cast<std::size_t>(mesh.cellCount());
  Centroids centroid(cells);
  for (std::size_t c = 0; c < cells; ++c)
    for (int d = 0; d < 3; ++d) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k)
        sum += mesh.xyz[3 * static_cast<std::size_t>(mesh.tets[4 * c + k]) + d];
      centroid[c][d] = 0.25 * sum;
    }
  std::vector<std::int64_t> order(cells);
  for (std::size_t c = 0; c < cells; ++c) order[c] = static_cast<std::int64_t>(c);
  std::vector<int> owner(cells, 0);
  bisect(centroid, order, 0, cells, 0, parts, owner);
  return owner;
}

std::vector<int> metisPartition(const TetMesh& mesh, int parts) {
#ifdef PBVR_HAVE_METIS
  if (mesh.cellCount() > std::numeric_limits<idx_t>::max() / 4 ||
      mesh.pointCount() > std::numeric_limits<idx_t>::max())
    throw InvalidArgumentError("the mesh is too large for this METIS build's index type");
  idx_t cells = static_cast<idx_t>(mesh.cellCount()), nodes = static_cast<idx_t>(mesh.pointCount());
  std::vector<idx_t> eptr(static_cast<std::size_t>(cells) + 1), eind(mesh.tets.size());
  for (idx_t c = 0; c <= cells; ++c) eptr[static_cast<std::size_t>(c)] = 4 * c;
  for (std::size_t k = 0; k < mesh.tets.size(); ++k) eind[k] = static_cast<idx_t>(mesh.tets[k]);
  idx_t common = 3, count = parts, objval = 0;
  std::vector<idx_t> epart(static_cast<std::size_t>(cells)), npart(static_cast<std::size_t>(nodes));
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 7;  // fixed: the same parts every run
  if (METIS_PartMeshDual(&cells, &nodes, eptr.data(), eind.data(), nullptr, nullptr, &common,
                         &count, nullptr, options, &objval, epart.data(), npart.data()) != METIS_OK)
    throw Error("METIS_PartMeshDual failed to cut " + std::to_string(cells) + " cells into " +
                std::to_string(parts) + " parts");
  return {epart.begin(), epart.end()};
#else
  (void)mesh;
  (void)parts;
  throw BackendUnavailableError(
      "this pbvr was built without METIS (Debian: libmetis-dev): use --partition rcb");
#endif
}

}  // namespace

const char* partitionName(Partition partition) {
  switch (partition) {
    case Partition::Contiguous:
      return "contiguous";
    case Partition::Scattered:
      return "scattered";
    case Partition::Random:
      return "random";
    case Partition::Rcb:
      return "rcb";
    case Partition::Metis:
      break;
  }
  return "metis";
}

Partition parsePartition(const std::string& name) {
  for (Partition p : {Partition::Contiguous, Partition::Scattered, Partition::Random,
                      Partition::Rcb, Partition::Metis})
    if (name == partitionName(p)) return p;
  throw InvalidArgumentError("unknown partition '" + name +
                             "' (choose contiguous, scattered, random, rcb or metis)");
}

bool metisCompiledIn() {
#ifdef PBVR_HAVE_METIS
  return true;
#else
  return false;
#endif
}

std::vector<int> partitionCells(const TetMesh& mesh, int parts, Partition partition) {
  if (parts < 1)
    throw InvalidArgumentError("a mesh is cut into at least one part, not " +
                               std::to_string(parts));
  const std::int64_t cells = mesh.cellCount();
  if (parts == 1) return std::vector<int>(static_cast<std::size_t>(cells), 0);
  if (partition == Partition::Rcb) return rcbPartition(mesh, parts);
  if (partition == Partition::Metis) return metisPartition(mesh, parts);
  std::vector<int> owner(static_cast<std::size_t>(cells));
  for (std::int64_t c = 0; c < cells; ++c) {
    std::uint64_t part = 0;
    if (partition == Partition::Random) {
      std::uint64_t z = static_cast<std::uint64_t>(c) + 0x9e3779b97f4a7c15ull;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      part = (z ^ (z >> 31)) % static_cast<std::uint64_t>(parts);
    } else if (partition == Partition::Scattered) {
      part = static_cast<std::uint64_t>(c % parts);
    } else {
      part = static_cast<std::uint64_t>(static_cast<Wide>(c) * static_cast<unsigned>(parts) /
                                        static_cast<Wide>(cells));
    }
    owner[static_cast<std::size_t>(c)] = static_cast<int>(part);
  }
  return owner;
}

TetMesh extractPart(const TetMesh& mesh, const std::vector<int>& owner, int part,
                    std::vector<std::int64_t>& cellIds) {
  if (owner.size() != static_cast<std::size_t>(mesh.cellCount()))
    throw InvalidArgumentError("the owner list has " + std::to_string(owner.size()) +
                               " entries for " + std::to_string(mesh.cellCount()) + " cells");
  TetMesh out;
  for (const TetMesh::Field& field : mesh.fields) out.fields.push_back({field.name, {}});
  std::unordered_map<std::int64_t, std::int64_t> local;
  cellIds.clear();
  for (std::int64_t c = 0; c < mesh.cellCount(); ++c) {
    if (owner[static_cast<std::size_t>(c)] != part) continue;
    cellIds.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t point = mesh.tets[static_cast<std::size_t>(4 * c + k)];
      auto [it, added] = local.emplace(point, out.pointCount());
      if (added) {
        for (int d = 0; d < 3; ++d)
          out.xyz.push_back(mesh.xyz[static_cast<std::size_t>(3 * point + d)]);
        for (std::size_t f = 0; f < mesh.fields.size(); ++f)
          out.fields[f].values.push_back(mesh.fields[f].values[static_cast<std::size_t>(point)]);
      }
      out.tets.push_back(it->second);
    }
  }
  return out;
}

}  // namespace pbvr::mpi
