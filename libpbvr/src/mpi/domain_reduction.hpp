// pbvr: exact sums over ranks: each rank's part gathered to every rank and
// added as integers, so every rank holds the same bits, equal to the sum over
// the whole mesh's cells (no floating-point reduction, whose result would
// depend on MPI's order of operations).
#pragma once

#include <mpi.h>

#include "pbvr/exact_sum.hpp"
#include "pbvr/keys.hpp"

namespace pbvr::mpi::detail {

/// The whole mesh's V_grid from the parts' exact volume sums (Scene::volumeSum).
double reduceVolume(MPI_Comm comm, int ranks, const ExactSum& local);
/// The whole mesh's expected candidates (Renderer::expectedCandidates).
CandidateSum reduceCandidates(MPI_Comm comm, int ranks, const CandidateSum& local);

}  // namespace pbvr::mpi::detail
