// pbvr-mpi-render: the compositing benchmark (docs/mpi.md). Every rank reads
// (or generates, --box) the mesh and keeps its share of the cells, as a
// solver's rank would hold its subdomain; --repeat N renders N frames and
// prints the median time of each stage (the slowest rank's) and the keys a
// rank sent; rank 0 writes the image. Rendering a mesh file, or a display
// wall, under mpirun is pbvr-render's job (tools/pbvr-render/distributed_render.hpp).
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "pbvr/mesh_generators.hpp"
#include "pbvr/mesh_partition.hpp"
#include "pbvr/mpi.hpp"
#include "pbvr/pbvr.hpp"

namespace {

struct Options {
  std::string mesh, output = "pbvr-mpi.png", compositing = "auto", density = "paper", field,
                    partition = "contiguous", tf = "rainbow";
  int box = 0, width = 512, height = 512, subpixel = 3, repeat = 1;
  double particles = 1e6, opacity = 0.5, unitDistance = 0.0;
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

int render(const Options& o, int rank, int ranks) {
  pbvr::TetMesh mesh;
  if (o.box > 0) {
    pbvr::GradedBoxOptions box;
    box.cubesPerAxis = o.box;
    mesh = pbvr::makeGradedBoxMesh(box);
  } else {
    mesh = pbvr::readMesh(o.mesh);
  }
  const std::vector<int> owner =
      pbvr::mpi::partitionOnRoot(MPI_COMM_WORLD, mesh, pbvr::mpi::parsePartition(o.partition));
  std::vector<std::int64_t> ids;
  const pbvr::TetMesh mine = pbvr::mpi::extractPart(mesh, owner, rank, ids);
  const pbvr::Bounds bounds =
      pbvr::mpi::reduceBounds(MPI_COMM_WORLD, pbvr::mpi::pointBounds(mine.view().points));
  const pbvr::Scene scene(mine.view(), o.field, pbvr::Subdomain{ids, 0, bounds});
  // The TF range and camera from the whole mesh, as one process would take them.
  float range[2] = {-scene.scalarMin(), scene.scalarMax()};
  MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
  pbvr::TransferFunction tf = pbvr::TransferFunction::preset(o.tf, static_cast<float>(o.opacity));
  tf.setRange(-range[0], range[1]);
  const pbvr::Camera camera = pbvr::Camera::frame(bounds, 1.0, 30.0, 20.0);
  pbvr::RenderSettings settings;
  settings.width = o.width;
  settings.height = o.height;
  settings.subpixelLevel = o.subpixel;
  settings.particleBudget = static_cast<std::uint64_t>(o.particles);
  if (o.density == "opacity") {
    settings.density = pbvr::DensityModel::OpacityCorrect;
    settings.unitDistance = o.unitDistance > 0.0 ? o.unitDistance : bounds.radius() / 10.0;
  }
  const pbvr::mpi::DisplayLayout layout =
      pbvr::mpi::DisplayLayout::rowBands(o.width, o.height, ranks);
  pbvr::mpi::DistributedRenderer renderer(MPI_COMM_WORLD);
  const pbvr::mpi::Compositing compositing = pbvr::mpi::parseCompositing(o.compositing);
  std::vector<double> keys, reduce, composite, superimpose, total;
  pbvr::Image own;
  for (int k = 0; k < o.repeat; ++k) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    own = renderer.render(scene, tf, camera, settings, layout, compositing);
    double times[5] = {renderer.lastStats().keysMs, renderer.lastStats().reduceMs,
                       renderer.lastStats().compositeMs, renderer.lastStats().superimposeMs,
                       (MPI_Wtime() - start) * 1e3};
    MPI_Allreduce(MPI_IN_PLACE, times, 5, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    keys.push_back(times[0]);
    reduce.push_back(times[1]);
    composite.push_back(times[2]);
    superimpose.push_back(times[3]);
    total.push_back(times[4]);
  }
  unsigned long long sent = renderer.lastStats().keysSent, most = 0, tiles = 0;
  unsigned long long touched = renderer.lastStats().tilesTouched;
  MPI_Reduce(&sent, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, 0, MPI_COMM_WORLD);
  MPI_Reduce(&touched, &tiles, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0)
    std::printf(
        "ranks %d, %lld cells, %dx%d l=%d, %s compositing (%s): median ms over %d frames, slowest "
        "rank: keys %.3f reduce %.3f composite %.3f superimpose %.3f frame %.3f; most keys sent "
        "by a rank %llu, tiles touched (sum over ranks) %llu\n",
        ranks, static_cast<long long>(mesh.cellCount()), o.width, o.height, o.subpixel,
        pbvr::mpi::compositingName(renderer.lastStats().used), o.compositing.c_str(), o.repeat,
        median(keys), median(reduce), median(composite), median(superimpose), median(total), most,
        tiles);
  const pbvr::Image full = renderer.gather(own, layout);
  if (rank == 0) pbvr::writePng(o.output, full);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  CLI::App app{"pbvr-mpi-render: a mesh rendered over MPI ranks"};
  Options o;
  app.add_option("mesh", o.mesh, "mesh file (.inp, .pbvm)");
  app.add_option("--box", o.box, "instead of a file: a generated graded box of N^3 cubes");
  app.add_option("-o,--output", o.output, "PNG");
  app.add_option("--field", o.field, "field (default: the first)");
  app.add_option("--width", o.width);
  app.add_option("--height", o.height);
  app.add_option("--subpixel", o.subpixel);
  app.add_option("--particles", o.particles);
  app.add_option("--opacity", o.opacity, "the TF's largest opacity");
  app.add_option("--density", o.density)->check(CLI::IsMember({"paper", "opacity"}));
  app.add_option("--unit-distance", o.unitDistance);
  app.add_option("--compositing", o.compositing)
      ->check(CLI::IsMember({"auto", "dense", "sparse", "binary-swap", "radix-k", "icet"}));
  app.add_option("--partition", o.partition, "how the cells are cut into the ranks' parts")
      ->check(CLI::IsMember({"contiguous", "scattered", "random", "rcb", "metis"}));
  app.add_option("--repeat", o.repeat, "frames to time");
  int code = 0;
  try {
    app.parse(argc, argv);
    if (o.mesh.empty() == (o.box == 0)) throw CLI::ValidationError("give a mesh file or --box N");
    code = render(o, rank, ranks);
  } catch (const CLI::ParseError& error) {
    if (rank == 0)
      code = app.exit(error);
    else
      code = 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pbvr-mpi-render: error (rank %d): %s\n", rank, error.what());
    code = 1;
  }
  MPI_Finalize();
  return code;
}
