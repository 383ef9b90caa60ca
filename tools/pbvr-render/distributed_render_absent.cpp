// pbvr-render built without MPI: one rank runs as one process; more would
// each write the whole image over one another, so they are refused.
#include <cstdlib>
#include <string>

#include "distributed_render.hpp"
#include "pbvr/error.hpp"

namespace pbvr::cli {

bool mpiCompiledIn() {
  return false;
}

int runDistributed(const Options& options) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"}) {
    const char* size = std::getenv(name);
    if (size != nullptr && std::atoi(size) > 1)
      throw UnsupportedError(
          "this pbvr-render was built without MPI (PBVR_WITH_MPI=OFF; Debian: libopenmpi-dev), "
          "so its " +
          std::string(size) + " ranks cannot share the mesh: run it as one process");
  }
  return runSingleProcess(options);
}

}  // namespace pbvr::cli
