// pbvr MPI tests (run under mpirun by CTest, tests/mpi/CMakeLists.txt): the
// composited image of a mesh cut into ranks' parts is bit-identical to the
// single-process image of the whole mesh, for contiguous, random, recursive
// coordinate bisection and METIS partitions, both density models, dense and sparse compositing, row
// bands gathered on rank 0 and display-wall tiles, progressive runs, the Gaussian with depth
// enhancement and pre-classification, and messages split into chunks. Every rank checks its own
// pixels against its crop of the single-process image, which it renders itself.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "pbvr/mesh_generators.hpp"
#include "pbvr/mesh_partition.hpp"
#include "pbvr/mpi.hpp"
#include "pbvr/pbvr.hpp"

namespace pbvr::mpitest {
namespace {

using mpi::DisplayLayout;
using mpi::Partition;

constexpr int kWidth = 64, kHeight = 48;

struct Checks {
  int rank = 0;
  int run = 0, failed = 0;
  void expect(bool ok, const std::string& what) {
    ++run;
    if (ok) return;
    ++failed;
    std::fprintf(stderr, "rank %d: FAILED: %s\n", rank, what.c_str());
  }
};

Image crop(const Image& full, const PixelRect& r) {
  Image out(r.width, r.height);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      out.pixels[static_cast<std::size_t>(y) * r.width + x] =
          full.pixels[static_cast<std::size_t>(r.y + y) * full.width + r.x + x];
  return out;
}

bool sameBits(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

/// Own region against the single-process image's crop (an empty region: an empty image).
bool ownMatches(const Image& own, const Image& full, const DisplayLayout& layout, int rank) {
  const PixelRect& region = layout.regions[static_cast<std::size_t>(rank)];
  if (region.width == 0 || region.height == 0) return own.pixels.empty();
  return sameBits(own, crop(full, region));
}

/// A wall of columns x rows tiles for `ranks` ranks, as square as divisors allow.
DisplayLayout wallFor(int ranks) {
  int rows = 1;
  for (int d = 1; d * d <= ranks; ++d)
    if (ranks % d == 0) rows = d;
  return DisplayLayout::wallTiles(kWidth, kHeight, ranks / rows, rows, ranks);
}

struct Case {
  const char* name;
  RenderSettings settings;
};

std::vector<Case> cases() {
  RenderSettings paper;
  paper.width = kWidth;
  paper.height = kHeight;
  paper.subpixelLevel = 3;
  paper.particleBudget = 150'000;
  paper.threads = 1;  // ranks share two cores
  paper.seed = 11;
  RenderSettings opacity = paper;
  opacity.density = DensityModel::OpacityCorrect;
  opacity.unitDistance = 0.3;
  opacity.particleBudget = 20'000;  // binds: the cap scales by the whole mesh's total
  RenderSettings filtered = paper;
  filtered.gaussian = true;
  filtered.depthEnhancement = true;
  filtered.classification = Classification::Pre;
  filtered.background = {0.1f, 0.2f, 0.3f, 1.0f};
  return {{"paper", paper}, {"opacity", opacity}, {"gaussian+depth+pre", filtered}};
}

void run(Checks& checks, int rank, int ranks) {
  GradedBoxOptions options;
  options.cubesPerAxis = 7;  // 2058 tets
  options.volumeDecades = 2.0;
  const TetMesh mesh = makeGradedBoxMesh(options);
  const Scene whole(mesh.view(), "radial");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.6f);
  tf.setRange(whole.scalarMin(), whole.scalarMax());
  const Camera camera = Camera::frame(whole.bounds(), 1.0, 30.0, 20.0);

  // The single-process images: one frame and a 3-frame progressive run per case.
  Renderer single(BackendKind::Cpu);
  const std::vector<Case> all = cases();
  std::vector<Image> expected, expectedProgressive;
  for (const Case& c : all) {
    const Frame frame = single.render(whole, tf, camera, c.settings);
    expected.push_back(frame.image);
    if (c.settings.density == DensityModel::OpacityCorrect)
      checks.expect(frame.stats.densityScale < 1.0, "the opacity case's cap binds");
    ProgressiveRenderer progressive(BackendKind::Cpu);
    for (int k = 0; k < 3; ++k) progressive.renderNext(whole, tf, camera, c.settings);
    expectedProgressive.push_back(progressive.average());
  }

  mpi::DistributedRenderer distributed(MPI_COMM_WORLD, BackendKind::Cpu);
  const DisplayLayout rows = DisplayLayout::rowBands(kWidth, kHeight, ranks);
  const DisplayLayout wall = wallFor(ranks);
  for (Partition partition :
       {Partition::Contiguous, Partition::Random, Partition::Rcb, Partition::Metis}) {
    const std::vector<int> owner = mpi::partitionOnRoot(MPI_COMM_WORLD, mesh, partition);
    std::vector<std::int64_t> ids;
    const TetMesh part = mpi::extractPart(mesh, owner, rank, ids);
    const Bounds bounds = mpi::reduceBounds(MPI_COMM_WORLD, mpi::pointBounds(part.view().points));
    const Scene mine(part.view(), "radial", Subdomain{ids, 0, bounds});
    const std::string where = std::string(mpi::partitionName(partition)) + ", " +
                              std::to_string(ranks) + " ranks, " + std::to_string(ids.size()) +
                              " cells here";

    for (std::size_t k = 0; k < all.size(); ++k) {
      const Case& c = all[k];
      const std::string what = where + ", " + c.name;
      std::vector<mpi::Compositing> ways = {mpi::Compositing::Sparse, mpi::Compositing::BinarySwap,
                                            mpi::Compositing::RadixK, mpi::Compositing::Auto};
      if (!c.settings.gaussian) ways.push_back(mpi::Compositing::Dense);
      // IceT: exact here too (no two ranks' particles in a subpixel at one depth).
      if (!c.settings.gaussian && mpi::haveIceT()) ways.push_back(mpi::Compositing::IceT);
      for (mpi::Compositing way : ways) {
        const Image& own = distributed.render(mine, tf, camera, c.settings, rows, way);
        checks.expect(ownMatches(own, expected[k], rows, rank),
                      what + ", " + mpi::compositingName(way) + ": row band");
        const Image full = distributed.gather(own, rows);
        if (rank == 0)
          checks.expect(sameBits(full, expected[k]),
                        what + ", " + mpi::compositingName(way) + ": gathered image");
        const Image& tile = distributed.render(mine, tf, camera, c.settings, wall, way);
        checks.expect(ownMatches(tile, expected[k], wall, rank),
                      what + ", " + mpi::compositingName(way) + ": wall tile");
      }
      const Image& mean = distributed.renderProgressive(mine, tf, camera, c.settings, rows, 3);
      checks.expect(ownMatches(mean, expectedProgressive[k], rows, rank),
                    what + ": 3 progressive frames");
    }
  }

  // RCB gives each part its share of the cells (to a cell per level of
  // bisection) and cuts the same way every time.
  const std::vector<int> rcb = mpi::partitionCells(mesh, ranks, Partition::Rcb);
  std::vector<std::int64_t> sizes(static_cast<std::size_t>(ranks), 0);
  for (int owner : rcb) ++sizes[static_cast<std::size_t>(owner)];
  for (int r = 0; r < ranks; ++r)
    checks.expect(std::abs(static_cast<double>(sizes[static_cast<std::size_t>(r)]) -
                           static_cast<double>(mesh.cellCount()) / ranks) <= 3.0,
                  "rcb part " + std::to_string(r) + " has " +
                      std::to_string(sizes[static_cast<std::size_t>(r)]) + " cells");
  checks.expect(rcb == mpi::partitionCells(mesh, ranks, Partition::Rcb), "rcb is deterministic");

  // Messages split into chunks of 1000 elements, as a frame past 2^31 keys
  // would be split into chunks of 2^30 (contiguous parts, paper mode).
  std::vector<std::int64_t> ids;
  const std::vector<int> owner = mpi::partitionCells(mesh, ranks, Partition::Contiguous);
  const TetMesh part = mpi::extractPart(mesh, owner, rank, ids);
  const Bounds bounds = mpi::reduceBounds(MPI_COMM_WORLD, mpi::pointBounds(part.view().points));
  const Scene mine(part.view(), "radial", Subdomain{ids, 0, bounds});
  if (mpi::haveIceT()) {
    bool refused = false;
    try {
      distributed.render(mine, tf, camera, all[2].settings, rows, mpi::Compositing::IceT);
    } catch (const InvalidArgumentError&) {
      refused = true;
    }
    checks.expect(refused, "icet refuses the Gaussian (its margins overlap)");
  }
  distributed.setMaxMessageElements(1000);
  for (mpi::Compositing way : {mpi::Compositing::Dense, mpi::Compositing::Sparse,
                               mpi::Compositing::BinarySwap, mpi::Compositing::RadixK}) {
    const Image& own = distributed.render(mine, tf, camera, all[0].settings, rows, way);
    checks.expect(ownMatches(own, expected[0], rows, rank),
                  std::string("1000-element messages, ") + mpi::compositingName(way));
    const Image full = distributed.gather(own, rows);
    if (rank == 0) checks.expect(sameBits(full, expected[0]), "1000-element gather");
  }
}

}  // namespace
}  // namespace pbvr::mpitest

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  pbvr::mpitest::Checks checks;
  checks.rank = rank;
  try {
    pbvr::mpitest::run(checks, rank, ranks);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rank %d: FAILED with an exception: %s\n", rank, error.what());
    checks.failed += 1;
  }
  int counts[2] = {checks.run, checks.failed}, total[2] = {0, 0};
  MPI_Reduce(counts, total, 2, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0)
    std::printf("pbvr MPI compositing, %d ranks: %d checks, %d failed\n", ranks, total[0],
                total[1]);
  int failed = 0;
  MPI_Allreduce(&checks.failed, &failed, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed == 0 ? 0 : 1;
}
