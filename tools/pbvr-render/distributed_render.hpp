// pbvr-render under mpirun: every rank reads the mesh, keeps its part (METIS
// or recursive coordinate bisection, --partition) and renders it; the frame
// is composited by depth over the ranks (pbvr/mpi.hpp), so the image, or each
// tile of a --tiles wall, is bit-identical to the single process's for the
// same frame count. docs/mpi.md.
#pragma once

#include "options.hpp"

namespace pbvr::cli {

/// The one-process run (main.cpp).
int runSingleProcess(const Options& options);

/// True when this build links MPI (PBVR_WITH_MPI).
bool mpiCompiledIn();

/// True when a launcher started this process as an MPI rank (Open MPI's,
/// PMI's, PMIx's or Hydra's environment): `mpirun -n 1` counts, a plain
/// command line does not.
bool launchedByMpi();
/// The rank the launcher gave this process (-1 when none): before MPI_Init,
/// so that a usage error is printed by rank 0 alone.
int launcherRank();

/// The distributed run (collective over MPI_COMM_WORLD, which it initializes
/// and finalizes). Without MPI in this build it throws UnsupportedError when
/// the launcher started more than one rank (each would write the whole image)
/// and runs as one process otherwise. Usage errors are printed by rank 0 only.
int runDistributed(const Options& options);

}  // namespace pbvr::cli
