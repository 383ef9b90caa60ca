// Every mesh of ../shared/data through the adapter (spx.inp through the core
// reader): tet counts of the documented split, volume, no cracks, a render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pbvr/io.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"
#include "support/source_cells.hpp"
#include "support/test_data.hpp"

namespace {

struct DataFile {
  const char* name;
  std::int64_t tets;  // after the split: hexahedra 6, pyramids 2, pentagonal prisms 9, ...
  // Cells whose split mixes orientations: not star-shaped from their smallest
  // point (can.vtu is a crushed can; some of its hexahedra are folded).
  std::int64_t foldedCells = 0;
};

// PentaHexa.vtk has 12 pentagonal and 30 hexagonal prisms collapsed into
// pyramids on point 0 (3 and 4 tets); uGridEx.vtk keeps its 2 hexahedra and 2 tets.
const DataFile kDataFiles[] = {
    {"spx.inp", 12'936},
    {"spx.vtu", 12'936},
    {"bluntfin.vtu", 187'395},
    {"post8750.vtk", 8'750},
    {"fire_ug_hex.vtu", 10'462 * 6},
    {"disk_out_ref.ex2", 7'472 * 6},
    {"can.vtu", 4'800 * 6, 39},
    {"AngularSector.vtk", 7'632 * 6 + 144 * 2},
    {"PentaHexa.vtk", 48 * 9 + 12 * 3 + 120 * 12 + 30 * 4},
    {"uGridEx.vtk", 2 * 6 + 2},
    {"CylinderLinear.vtk", 1'522},
    {"tetraMesh.vtk", 160},
    {"Tetrahedron.vtu", 96},
    {"quadraticTetra01.vtu", 1},
};

void PrintTo(const DataFile& file, std::ostream* out) {
  *out << file.name;
}

class DataFiles : public testing::TestWithParam<DataFile> {};

// The file's tets as the renderer gets them, the source cells they came from,
// and the source grid as VTK reads it. The core reader's files (spx.inp) are tets
// already; their source is the same tets handed to VTK.
struct Loaded {
  pbvr::TetMesh core;                        // spx.inp
  std::optional<pbvr::vtk::VtkTetMesh> vtk;  // every other file
  vtkSmartPointer<vtkDataObject> source;
  std::vector<std::int64_t> sourceCells;
  const pbvr::TetMeshView& view() const { return vtk ? vtk->view() : coreView; }
  pbvr::TetMeshView coreView;
};

Loaded load(const std::string& name) {
  Loaded loaded;
  const std::string path = pbvr::test::dataFile(name);
  if (pbvr::vtk::isVtkFile(path)) {
    loaded.source = pbvr::vtk::readDataObject(path);
    loaded.vtk = pbvr::vtk::fromVtk(loaded.source);
    loaded.sourceCells = loaded.vtk->sourceCells();
    return loaded;
  }
  loaded.core = pbvr::readMesh(path);
  loaded.coreView = loaded.core.view();
  const std::string copy = testing::TempDir() + "/pbvr-test-" + name + ".vtu";
  pbvr::vtk::writeVtu(copy, loaded.core);
  loaded.source = pbvr::vtk::readDataObject(copy);
  std::filesystem::remove(copy);
  loaded.sourceCells.resize(static_cast<std::size_t>(loaded.core.cellCount()));
  std::iota(loaded.sourceCells.begin(), loaded.sourceCells.end(), 0);
  return loaded;
}

TEST(DataFolder, EveryMeshFileIsTested) {
  for (const auto& entry : std::filesystem::directory_iterator(pbvr::test::dataDir())) {
    const std::string name = entry.path().filename().string();
    if (name == "README.md") continue;
    const bool listed = std::any_of(std::begin(kDataFiles), std::end(kDataFiles),
                                    [&](const DataFile& file) { return name == file.name; });
    EXPECT_TRUE(listed) << name << " is in the data folder but not in kDataFiles";
  }
}

TEST_P(DataFiles, TetCountIsTheDocumentedSplit) {
  const Loaded loaded = load(GetParam().name);
  EXPECT_EQ(loaded.view().tets.cellCount, GetParam().tets);
  // The same count from VTK's description of the cells, collapsed ones included.
  const pbvr::test::SourceFacts facts = pbvr::test::analyzeSource(loaded.source);
  EXPECT_EQ(loaded.view().tets.cellCount, facts.expectedTets);
  if (!loaded.vtk) return;
  EXPECT_EQ(loaded.vtk->report().cells3D, facts.cells3D);
  EXPECT_EQ(loaded.vtk->report().collapsedTetsSkipped, 0);
}

TEST_P(DataFiles, VolumeIsTheSourceVolume) {
  const Loaded loaded = load(GetParam().name);
  const pbvr::TetMeshView& view = loaded.view();
  const pbvr::test::SourceFacts facts = pbvr::test::analyzeSource(loaded.source);
  const std::vector<std::int64_t>& sourceCells = loaded.sourceCells;
  const std::size_t cells = facts.boundedVolume.size();
  std::vector<double> signedSplit(cells, 0.0), split(cells, 0.0);
  for (std::int64_t t = 0; t < view.tets.cellCount; ++t) {
    const double volume = pbvr::test::signedTetVolume(view, t);
    signedSplit[sourceCells[t]] += volume;
    split[sourceCells[t]] += std::abs(volume);
  }

  double total = 0.0, bounded = 0.0, planarSplit = 0.0, planarVtk = 0.0, vtkTotal = 0.0;
  std::int64_t planarCells = 0, folded = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const double tolerance = 1e-9 * facts.boundedVolume[c] + 1e-13 * facts.scale[c];
    // The tets fill exactly the region the cell's faces bound...
    ASSERT_NEAR(std::abs(signedSplit[c]), facts.boundedVolume[c], tolerance) << "cell " << c;
    // ...and, unless the cell is folded, none overlaps another.
    if (split[c] > std::abs(signedSplit[c]) + tolerance) ++folded;
    total += split[c];
    bounded += facts.boundedVolume[c];
    vtkTotal += facts.vtkVolume[c];
    if (facts.planar[c]) {
      ++planarCells;
      planarSplit += split[c];
      planarVtk += facts.vtkVolume[c];
      // With planar faces the volume is unambiguous: VTK's own triangulation agrees.
      ASSERT_NEAR(split[c], facts.vtkVolume[c], 1e-9 * facts.vtkVolume[c] + 1e-13 * facts.scale[c])
          << "planar cell " << c;
    }
  }
  EXPECT_EQ(folded, GetParam().foldedCells);
  if (folded == 0) {
    EXPECT_NEAR(total, bounded, 1e-9 * bounded);
  }
  EXPECT_NEAR(planarSplit, planarVtk, 1e-9 * planarVtk);
  std::printf(
      "%s: %lld of %zu cells linear and planar, %lld folded; volume %.17g, bounded by the "
      "faces %.17g (%+.1e), vtkCellSizeFilter %.17g (%+.1e)\n",
      GetParam().name, static_cast<long long>(planarCells), cells, static_cast<long long>(folded),
      total, bounded, (total - bounded) / bounded, vtkTotal, (total - vtkTotal) / vtkTotal);
}

TEST_P(DataFiles, NoCracks) {
  const Loaded loaded = load(GetParam().name);
  const pbvr::test::TriangleSharing sharing = pbvr::test::triangleSharing(loaded.view());
  EXPECT_EQ(sharing.overShared, 0);
  // A crack leaves triangles unshared inside the mesh: the boundary would grow.
  const pbvr::test::SourceFacts facts = pbvr::test::analyzeSource(loaded.source);
  EXPECT_EQ(sharing.boundary, facts.boundaryTriangles);
}

TEST_P(DataFiles, RendersAnImage) {
  const Loaded loaded = load(GetParam().name);
  const pbvr::Scene scene(loaded.view(), "");
  // Constant opacity: every part of the mesh emits, whatever its scalar.
  pbvr::TransferFunction tf = pbvr::TransferFunction::fromControlPoints(
      {{0.0f, {0.0f, 0.0f, 1.0f, 0.5f}}, {1.0f, {1.0f, 0.0f, 0.0f, 0.5f}}});
  if (scene.scalarMin() < scene.scalarMax()) tf.setRange(scene.scalarMin(), scene.scalarMax());
  pbvr::RenderSettings settings;
  settings.width = 96;
  settings.height = 96;
  settings.particleBudget = 200'000;
  const pbvr::Camera camera = pbvr::Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  pbvr::Renderer renderer(pbvr::BackendKind::Cpu);
  const pbvr::Frame frame = renderer.render(scene, tf, camera, settings);
  std::int64_t hit = 0;
  for (const pbvr::Rgba& pixel : frame.image.pixels) {
    ASSERT_TRUE(std::isfinite(pixel.r) && std::isfinite(pixel.g) && std::isfinite(pixel.b) &&
                std::isfinite(pixel.a));
    if (pixel.a > 0.0f) ++hit;
  }
  // The camera frames every point, those of ignored cells too: the single tet
  // of quadraticTetra01.vtu covers about 2% of the image, the others far more.
  EXPECT_GT(static_cast<double>(hit) / static_cast<double>(frame.image.pixels.size()), 0.01);
}

INSTANTIATE_TEST_SUITE_P(, DataFiles, testing::ValuesIn(kDataFiles),
                         [](const testing::TestParamInfo<DataFile>& info) {
                           std::string name = info.param.name;
                           std::replace_if(
                               name.begin(), name.end(), [](char c) { return !std::isalnum(c); },
                               '_');
                           return name;
                         });

}  // namespace
