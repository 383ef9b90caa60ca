#include "partition.hpp"

#include <metis.h>

#include <stdexcept>
#include <unordered_map>

namespace pbvr::mpitest {

const char* partitionName(Partition partition) {
  switch (partition) {
    case Partition::Contiguous:
      return "contiguous";
    case Partition::Random:
      return "random";
    case Partition::Metis:
      break;
  }
  return "metis";
}

namespace {

std::vector<int> metisPartition(const TetMesh& mesh, int ranks) {
  const auto cells = static_cast<idx_t>(mesh.cellCount());
  auto nodes = static_cast<idx_t>(mesh.pointCount());
  std::vector<idx_t> eptr(static_cast<std::size_t>(cells) + 1), eind(mesh.tets.size());
  for (idx_t c = 0; c <= cells; ++c) eptr[static_cast<std::size_t>(c)] = 4 * c;
  for (std::size_t k = 0; k < mesh.tets.size(); ++k) eind[k] = static_cast<idx_t>(mesh.tets[k]);
  idx_t common = 3, parts = ranks, objval = 0;
  idx_t ncells = cells;
  std::vector<idx_t> epart(static_cast<std::size_t>(cells)), npart(static_cast<std::size_t>(nodes));
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 7;
  if (METIS_PartMeshDual(&ncells, &nodes, eptr.data(), eind.data(), nullptr, nullptr, &common,
                         &parts, nullptr, options, &objval, epart.data(), npart.data()) != METIS_OK)
    throw std::runtime_error("METIS_PartMeshDual failed");
  return {epart.begin(), epart.end()};
}

}  // namespace

std::vector<int> partitionCells(const TetMesh& mesh, int ranks, Partition partition) {
  const std::int64_t cells = mesh.cellCount();
  std::vector<int> owner(static_cast<std::size_t>(cells));
  if (partition == Partition::Metis && ranks > 1) return metisPartition(mesh, ranks);
  for (std::int64_t c = 0; c < cells; ++c) {
    if (partition == Partition::Random) {
      // splitmix64 of the id: scattered, and the same on every rank.
      std::uint64_t z = static_cast<std::uint64_t>(c) + 0x9e3779b97f4a7c15ull;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      owner[static_cast<std::size_t>(c)] = static_cast<int>((z ^ (z >> 31)) % ranks);
    } else {
      owner[static_cast<std::size_t>(c)] = static_cast<int>(c * ranks / cells);
    }
  }
  return owner;
}

TetMesh extractPart(const TetMesh& mesh, const std::vector<int>& owner, int rank,
                    std::vector<std::int64_t>& cellIds) {
  TetMesh part;
  for (const TetMesh::Field& field : mesh.fields) part.fields.push_back({field.name, {}});
  std::unordered_map<std::int64_t, std::int64_t> local;
  cellIds.clear();
  for (std::int64_t c = 0; c < mesh.cellCount(); ++c) {
    if (owner[static_cast<std::size_t>(c)] != rank) continue;
    cellIds.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t point = mesh.tets[static_cast<std::size_t>(4 * c + k)];
      auto [it, added] = local.emplace(point, part.pointCount());
      if (added) {
        for (int d = 0; d < 3; ++d)
          part.xyz.push_back(mesh.xyz[static_cast<std::size_t>(3 * point + d)]);
        for (std::size_t f = 0; f < mesh.fields.size(); ++f)
          part.fields[f].values.push_back(mesh.fields[f].values[static_cast<std::size_t>(point)]);
      }
      part.tets.push_back(it->second);
    }
  }
  return part;
}

}  // namespace pbvr::mpitest
