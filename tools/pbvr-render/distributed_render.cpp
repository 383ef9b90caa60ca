// pbvr-render under mpirun (distributed_render.hpp).
#include "distributed_render.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "camera_input.hpp"
#include "display_wall.hpp"
#include "image_output.hpp"
#include "mesh_input.hpp"
#include "pbvr/mpi.hpp"
#include "pbvr/pbvr.hpp"
#include "scene_input.hpp"

namespace pbvr::cli {
namespace {

/// MPI_Init/MPI_Finalize around the run.
class MpiSession {
 public:
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (initialized == 0 && MPI_Init(nullptr, nullptr) != MPI_SUCCESS)
      throw Error("MPI_Init failed");
  }
  ~MpiSession() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized == 0) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// The counters of the ranks' frames summed, the times the slowest rank's.
FrameStats combineStats(MPI_Comm comm, const mpi::CompositeStats& own, double totalMs) {
  FrameStats stats = own.frame;
  unsigned long long counts[8] = {static_cast<unsigned long long>(stats.cells),
                                  static_cast<unsigned long long>(stats.cellsSkipped),
                                  stats.particlesGenerated,
                                  stats.particlesCulled,
                                  stats.particlesEmitted,
                                  stats.particlesProjected,
                                  stats.bytesUploaded,
                                  stats.bytesDownloaded};
  MPI_Allreduce(MPI_IN_PLACE, counts, 8, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  stats.cells = static_cast<std::int64_t>(counts[0]);
  stats.cellsSkipped = static_cast<std::int64_t>(counts[1]);
  stats.particlesGenerated = counts[2];
  stats.particlesCulled = counts[3];
  stats.particlesEmitted = counts[4];
  stats.particlesProjected = counts[5];
  stats.bytesUploaded = counts[6];
  stats.bytesDownloaded = counts[7];
  double expected = stats.expectedCandidates;
  MPI_Allreduce(MPI_IN_PLACE, &expected, 1, MPI_DOUBLE, MPI_SUM, comm);
  stats.expectedCandidates = expected;
  double times[6] = {own.keysMs,        own.reduceMs, own.compositeMs,
                     own.superimposeMs, totalMs,      stats.gpuMs};
  MPI_Allreduce(MPI_IN_PLACE, times, 6, MPI_DOUBLE, MPI_MAX, comm);
  // The stages of one rank's frame stand for none of the whole: the stats
  // name the distributed frame's stages, each the slowest rank's.
  stats.stageMs = {{"keys", times[0]},
                   {"mpi_reduce", times[1]},
                   {"composite", times[2]},
                   {"superimpose", times[3]}};
  stats.totalMs = times[4];
  stats.gpuMs = times[5];
  return stats;
}

struct Inputs {
  TransferFunction tf;
  Camera camera;
  std::string field;
  TetMesh part;
  std::vector<std::int64_t> cellIds;
  Bounds bounds;
};

/// Every rank reads the mesh and resolves the TF, range, unit distance and
/// camera from the whole of it, as one process does; then keeps its part.
Inputs readInputs(MPI_Comm comm, int rank, int ranks, Options& options) {
  Inputs in;
  TetMesh mesh;
  mpi::together(comm, [&] {
    in.tf = loadTransferFunction(options);
    mesh = loadMesh(options);
    in.field = chooseField(options, mesh);
    const Scene whole(mesh.view(), in.field);
    if (options.unitDistanceFromMesh) options.settings.unitDistance = unitDistanceOfMesh(whole);
    setRange(in.tf, options, whole);
    in.camera = makeCamera(options, whole.bounds());
    in.bounds = mpi::pointBounds(mesh.view().points);
  });
  const mpi::Partition partition = !options.partition.empty()
                                       ? mpi::parsePartition(options.partition)
                                   : mpi::metisCompiledIn() ? mpi::Partition::Metis
                                                            : mpi::Partition::Rcb;
  std::vector<int> owner;
  try {
    owner = mpi::partitionOnRoot(comm, mesh, partition);
  } catch (const InvalidArgumentError&) {
    if (rank != 0) throw mpi::FailedOnAnotherRank();
    throw;
  }
  in.part = mpi::extractPart(mesh, owner, rank, in.cellIds);
  long long fewest = static_cast<long long>(in.cellIds.size());
  MPI_Allreduce(MPI_IN_PLACE, &fewest, 1, MPI_LONG_LONG, MPI_MIN, comm);
  if (fewest == 0)
    throw UsageError("the mesh's " + std::to_string(mesh.cellCount()) + " cells, cut by " +
                     mpi::partitionName(partition) + ", leave a rank of " + std::to_string(ranks) +
                     " without a cell: run fewer ranks or choose another --partition");
  return in;
}

/// Whole images and walls of up to one tile a rank: each tile's owner
/// composites and writes it. A wall of more tiles than ranks is rendered in
/// row bands, gathered on rank 0 and cut there.
int render(MPI_Comm comm, int rank, int ranks, Options options) {
  if (options.reference)
    throw UsageError("--reference integrates the whole mesh in one process: run it without mpirun");
  if (options.adaptive)
    throw UsageError("--adaptive renders regions of one process's image: run it without mpirun");
  Inputs in = readInputs(comm, rank, ranks, options);
  std::optional<Scene> part;  // made on every rank or on none
  mpi::together(comm, [&] {
    part.emplace(in.part.view(), in.field, Subdomain{in.cellIds, 0, in.bounds});
  });
  const Scene& scene = *part;
  const int width = options.settings.width, height = options.settings.height;
  const bool tilesOwned = options.wall && options.wall->tiles() <= ranks;
  mpi::DisplayLayout layout = mpi::DisplayLayout::rowBands(width, height, ranks);
  if (tilesOwned) {
    layout.regions.assign(static_cast<std::size_t>(ranks), PixelRect{});
    for (int t = 0; t < options.wall->tiles(); ++t)
      layout.regions[static_cast<std::size_t>(t)] = options.wall->tile(t);
  }
  mpi::DistributedRenderer renderer(comm, options.backend);
  const mpi::Compositing compositing = mpi::parseCompositing(options.compositing);
  MPI_Barrier(comm);
  const auto start = std::chrono::steady_clock::now();
  StopReason reason = StopReason::Frames;
  const Image& own =
      options.frames > 1
          ? renderer.renderUntil(scene, in.tf, in.camera, options.settings, layout,
                                 {.targetRmse = options.targetError,
                                  .timeBudgetMs = options.timeBudgetMs,
                                  .maxFrames = options.frames},
                                 &reason, compositing)
          : renderer.render(scene, in.tf, in.camera, options.settings, layout, compositing);
  const double totalMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  if (tilesOwned) {
    const PixelRect& mine = layout.regions[static_cast<std::size_t>(rank)];
    mpi::together(comm, [&] {
      if (mine.width > 0) writeImage(tilePath(options.outputPath, rank), own);
    });
    if (!options.overviewPath.empty()) {
      const Image wall = renderer.gather(own, layout);
      if (rank == 0) {
        std::vector<Image> tiles;
        for (int t = 0; t < options.wall->tiles(); ++t)
          tiles.push_back(cropImage(wall, options.wall->tile(t)));
        writeImage(options.overviewPath, wallOverview(*options.wall, tiles));
      }
    }
  } else {
    const Image whole = renderer.gather(own, layout);
    if (rank == 0) writeOutput(options, whole);
  }

  FrameStats stats = combineStats(comm, renderer.lastStats(), totalMs);
  if (options.frames > 1) stats.stoppedBy = stopReasonName(reason);
  long long cells = static_cast<long long>(in.cellIds.size());
  std::vector<long long> all(static_cast<std::size_t>(ranks));
  MPI_Gather(&cells, 1, MPI_LONG_LONG, all.data(), 1, MPI_LONG_LONG, 0, comm);
  if (rank != 0) return 0;
  const std::vector<std::int64_t> cellsPerRank(all.begin(), all.end());
  if (!options.statsPath.empty()) writeStats(options.statsPath, stats, cellsPerRank);
  printSummary(options, stats,
               ", " + std::to_string(ranks) + " ranks, " +
                   mpi::compositingName(renderer.lastStats().used) + " compositing");
  return 0;
}

}  // namespace

bool mpiCompiledIn() {
  return true;
}

int runDistributed(const Options& options) {
  const MpiSession session;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  try {
    if (options.info) {
      if (rank == 0) std::cout << meshInfo(options);
      return 0;
    }
    return render(MPI_COMM_WORLD, rank, ranks, options);
  } catch (const mpi::FailedOnAnotherRank&) {
    return 1;  // the rank where it failed says why
  } catch (const UsageError&) {
    // The same on every rank (the command line and the mesh are): one copy.
    if (rank != 0) return 2;
    throw;
  }
}

}  // namespace pbvr::cli
