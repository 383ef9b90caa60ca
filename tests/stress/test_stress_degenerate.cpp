// Slivers and near-degenerate tets among normal ones (issue 21): the
// degenerate ones are counted and draw nothing, the tiny and thin ones draw
// what their volume asks (next to nothing), and the image is the one of the
// mesh without them.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "pbvr/image_metrics.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

using Point = std::array<double, 3>;

std::int64_t addPoint(TetMesh& mesh, const Point& p) {
  mesh.xyz.insert(mesh.xyz.end(), p.begin(), p.end());
  mesh.fields[0].values.push_back(p[0]);  // the field is x
  return mesh.pointCount() - 1;
}

Point corner(const TetMesh& mesh, std::int64_t cell, int k) {
  const std::int64_t p = mesh.tets[4 * cell + k];
  return {mesh.xyz[3 * p], mesh.xyz[3 * p + 1], mesh.xyz[3 * p + 2]};
}

Point lerp(const Point& a, const Point& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

struct StressedMesh {
  TetMesh mesh;
  std::int64_t degenerate = 0;  // cells added that validation must call degenerate
};

// xRampBox(6) (1296 tets in [-1, 1]^3) with, inside every 40th cell c of
// volume V:
//  * degenerate: a flat tet on c's face 0-1-2 with its apex 1e-30 * V above
//    the face's centre (a volume of 1e-30 V, below kDegenerateRelativeVolume
//    * L^3; the offset vanishes in double), a tet with a repeated corner, one
//    with four collinear corners;
//  * not degenerate: a well-shaped tet 1e-10 of c's size (volume 1e-30 V; in
//    float its corners collapse onto one point) and a sliver whose apex is
//    1e-8 of the edge above the face (volume about 1e-8 V, above the
//    threshold).
StressedMesh withSlivers() {
  StressedMesh s{test::xRampBox(6)};
  TetMesh& m = s.mesh;
  const std::int64_t cells = m.cellCount();
  for (std::int64_t c = 0; c < cells; c += 40) {
    const Point a = corner(m, c, 0), b = corner(m, c, 1), d = corner(m, c, 2), e = corner(m, c, 3);
    const Point centre = lerp(lerp(a, b, 0.5), d, 1.0 / 3.0);
    const std::int64_t ia = m.tets[4 * c], ib = m.tets[4 * c + 1], id = m.tets[4 * c + 2];
    const std::int64_t flatApex = addPoint(m, lerp(centre, e, 1e-30));
    const std::int64_t mid1 = addPoint(m, lerp(a, b, 0.25));
    const std::int64_t mid2 = addPoint(m, lerp(a, b, 0.5));
    const std::int64_t mid3 = addPoint(m, lerp(a, b, 0.75));
    m.tets.insert(m.tets.end(), {ia, ib, id, flatApex});  // flat
    m.tets.insert(m.tets.end(), {ia, ib, id, ia});        // repeated corner
    m.tets.insert(m.tets.end(), {ia, mid1, mid2, mid3});  // collinear
    s.degenerate += 3;
    std::int64_t tiny[4];
    for (int k = 0; k < 4; ++k) tiny[k] = addPoint(m, lerp(centre, corner(m, c, k), 1e-10));
    m.tets.insert(m.tets.end(), {tiny[0], tiny[1], tiny[2], tiny[3]});
    const std::int64_t sliverApex = addPoint(m, lerp(centre, e, 1e-8));
    m.tets.insert(m.tets.end(), {ia, ib, id, sliverApex});
  }
  return s;
}

Frame render(BackendKind backend, const TetMesh& mesh, DensityModel density, std::uint64_t seed) {
  const Scene scene(mesh.view(), "x");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.6f);
  tf.setRange(-1.0f, 1.0f);
  RenderSettings settings;
  settings.width = settings.height = 48;
  settings.subpixelLevel = 2;
  settings.particleBudget = 200'000;
  settings.density = density;
  settings.unitDistance = 0.5;
  settings.seed = seed;
  return test::renderFramed(backend, scene, tf, settings);
}

using StressDegenerate = test::BackendTest;

TEST_P(StressDegenerate, SliversAreCountedDrawNothingAndLeaveTheImage) {
  const StressedMesh stressed = withSlivers();
  const TetMesh plain = test::xRampBox(6);
  EXPECT_EQ(validateMesh(stressed.mesh.view()).degenerateCells, stressed.degenerate);
  for (const DensityModel density : {DensityModel::Paper, DensityModel::OpacityCorrect}) {
    SCOPED_TRACE(density == DensityModel::Paper ? "paper" : "opacity");
    const Frame with = render(GetParam(), stressed.mesh, density, 1);
    const Frame without = render(GetParam(), plain, density, 1);
    const Frame otherSeed = render(GetParam(), plain, density, 2);
    EXPECT_EQ(with.stats.cellsSkipped, stressed.degenerate);
    EXPECT_EQ(without.stats.cellsSkipped, 0);
    EXPECT_EQ(test::firstBadPixel(with.image), -1);
    EXPECT_GT(test::coverage(without.image), 0.2);
    // The added cells hold 1e-8 of the volume: the expected number of their
    // candidates is below 1e-2, and every other cell draws the same
    // candidates as without them (a count is a function of seed, cell and
    // mean, and the means change by 1e-8 at most).
    EXPECT_LT(compareImages(with.image, without.image).rmse,
              0.05 * compareImages(otherSeed.image, without.image).rmse);
  }
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressDegenerate);

}  // namespace
}  // namespace pbvr
