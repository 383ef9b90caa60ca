// pbvr-mpi-render: renders a mesh over MPI ranks (pbvr/mpi.hpp). Every rank
// reads (or generates) the mesh and keeps its share of the cells, as a
// solver's rank would hold its subdomain; the image is composited from the
// ranks' keys and written by rank 0, or, with --wall, each tile by its owner.
// --repeat N renders N frames and prints the median time of each stage (the
// slowest rank's) for the compositing benchmark (docs/mpi.md).
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "pbvr/mesh_generators.hpp"
#include "pbvr/mpi.hpp"
#include "pbvr/pbvr.hpp"

namespace {

struct Options {
  std::string mesh, output = "pbvr-mpi.png", compositing = "auto", density = "paper", field, wall,
                    partition = "contiguous", tf = "rainbow";
  int box = 0, width = 512, height = 512, subpixel = 3, repeat = 1;
  double particles = 1e6, opacity = 0.5, unitDistance = 0.0;
};

/// The cells of `rank`: a block of consecutive cells, or every ranks-th cell
/// (a scattered partition: every rank's keys cover the whole image).
pbvr::TetMesh part(const pbvr::TetMesh& mesh, int rank, int ranks, bool scattered,
                   std::vector<std::int64_t>& ids) {
  pbvr::TetMesh out;
  for (const auto& field : mesh.fields) out.fields.push_back({field.name, {}});
  std::vector<std::int64_t> local(static_cast<std::size_t>(mesh.pointCount()), -1);
  const std::int64_t cells = mesh.cellCount();
  for (std::int64_t c = 0; c < cells; ++c) {
    const bool mine = scattered ? c % ranks == rank : c * ranks / cells == rank;
    if (!mine) continue;
    ids.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t p = mesh.tets[static_cast<std::size_t>(4 * c + k)];
      if (local[static_cast<std::size_t>(p)] < 0) {
        local[static_cast<std::size_t>(p)] = out.pointCount();
        for (int d = 0; d < 3; ++d)
          out.xyz.push_back(mesh.xyz[static_cast<std::size_t>(3 * p + d)]);
        for (std::size_t f = 0; f < mesh.fields.size(); ++f)
          out.fields[f].values.push_back(mesh.fields[f].values[static_cast<std::size_t>(p)]);
      }
      out.tets.push_back(local[static_cast<std::size_t>(p)]);
    }
  }
  return out;
}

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
  std::vector<std::int64_t> ids;
  const pbvr::TetMesh mine = part(mesh, rank, ranks, o.partition == "scattered", ids);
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
  pbvr::mpi::DisplayLayout layout = pbvr::mpi::DisplayLayout::rowBands(o.width, o.height, ranks);
  int columns = 0, rows = 0;
  if (!o.wall.empty()) {
    if (std::sscanf(o.wall.c_str(), "%dx%d", &columns, &rows) != 2)
      throw pbvr::InvalidArgumentError("--wall takes COLUMNSxROWS, not " + o.wall);
    layout = pbvr::mpi::DisplayLayout::wallTiles(o.width, o.height, columns, rows, ranks);
  }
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
  if (!o.wall.empty()) {
    const pbvr::PixelRect& region = layout.regions[static_cast<std::size_t>(rank)];
    if (region.width > 0) {
      const std::string name = o.output + "." + std::to_string(region.x / (o.width / columns)) +
                               "_" + std::to_string(region.y / (o.height / rows)) + ".png";
      pbvr::writePng(name, own);
    }
    return 0;
  }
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
  app.add_option("-o,--output", o.output, "PNG (with --wall: prefix of the tiles' PNGs)");
  app.add_option("--field", o.field, "field (default: the first)");
  app.add_option("--width", o.width);
  app.add_option("--height", o.height);
  app.add_option("--subpixel", o.subpixel);
  app.add_option("--particles", o.particles);
  app.add_option("--opacity", o.opacity, "the TF's largest opacity");
  app.add_option("--density", o.density)->check(CLI::IsMember({"paper", "opacity"}));
  app.add_option("--unit-distance", o.unitDistance);
  app.add_option("--compositing", o.compositing)
      ->check(CLI::IsMember({"auto", "dense", "sparse", "binary-swap"}));
  app.add_option("--partition", o.partition)->check(CLI::IsMember({"contiguous", "scattered"}));
  app.add_option("--wall", o.wall, "COLUMNSxROWS tiles, each written by its owner");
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
