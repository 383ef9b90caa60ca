// The opacity-correct density model, on every built backend: closed-form
// transmittance through a homogeneous box, work skipped for transparent and
// hidden cells, and the budget cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/opacity_density.hpp"
#include "core/tet_sampling.hpp"
#include "frame_plan.hpp"

#include "pbvr/camera.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

using test::BackendTest;

/// The box [-1, 1]^3 in 6 * 4^3 tets with the constant field "c" = 0.5.
TetMesh constantBox() {
  GradedBoxOptions options;
  options.cubesPerAxis = 4;
  options.volumeDecades = 0.0;
  TetMesh mesh = makeGradedBoxMesh(options);
  mesh.fields = {{"c", std::vector<double>(static_cast<std::size_t>(mesh.pointCount()), 0.5)}};
  return mesh;
}

/// Opacity `alpha` everywhere, colour (1, 0.5, 0).
TransferFunction constantTf(float alpha) {
  return TransferFunction({{1.0f, 0.5f, 0.0f, alpha}, {1.0f, 0.5f, 0.0f, alpha}}, 0.0f, 1.0f);
}

/// Perspective, from (0, 0, 5) towards the origin.
Camera cameraOnZ() {
  Camera camera;
  camera.eye = {0, 0, 5};
  camera.nearPlane = 1;
  camera.farPlane = 10;
  return camera;
}

RenderSettings opacitySettings() {
  RenderSettings settings;
  settings.width = settings.height = 48;
  settings.subpixelLevel = 2;
  settings.density = DensityModel::OpacityCorrect;
  settings.unitDistance = 2.0;
  settings.particleBudget = 1ull << 36;  // never binds here
  settings.background = {0.0f, 0.0f, 1.0f, 1.0f};
  return settings;
}

class OpacityMode : public BackendTest {};

// Every ray crosses the box (length L along it), so the hit fraction is
// 1 - (1 - alpha)^(L / d) and the colour mixes the TF colour and the
// background by it. The perspective eye is close (depth 1 to 3): A_sub varies
// ninefold across the box, so a density without its 1 / (z^2 cos) factor
// would be far off.
TEST_P(OpacityMode, HomogeneousBoxHasTheClosedFormTransmittance) {
  const TetMesh mesh = constantBox();
  const Scene scene(mesh.view(), "c");
  const float alpha = 0.5f;
  const TransferFunction tf = constantTf(alpha);
  const RenderSettings settings = opacitySettings();

  Camera orthographic;
  orthographic.eye = {0, 0, 5};
  orthographic.projection = Projection::Orthographic;
  orthographic.orthoHeight = 1.5;
  orthographic.nearPlane = 1;
  orthographic.farPlane = 10;
  Camera perspective;
  perspective.eye = {0, 0, 2};
  perspective.fovYDegrees = 24;  // the far face's corner rays stay inside the box
  perspective.nearPlane = 0.5;
  perspective.farPlane = 10;

  for (const Camera& camera : {orthographic, perspective}) {
    SCOPED_TRACE(camera.projection == Projection::Orthographic ? "orthographic" : "perspective");
    ProgressiveRenderer progressive(GetParam());
    for (int k = 0; k < 4; ++k) progressive.renderNext(scene, tf, camera, settings);
    const Image& image = progressive.average();
    double measured = 0.0, expected = 0.0, measuredGreen = 0.0, expectedGreen = 0.0;
    const double f = 0.5 * settings.height / std::tan(camera.fovYDegrees * M_PI / 360.0);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const double u = (x + 0.5 - 0.5 * image.width) / f, v = (y + 0.5 - 0.5 * image.height) / f;
        const double length = camera.projection == Projection::Orthographic
                                  ? 2.0
                                  : 2.0 * std::sqrt(1 + u * u + v * v);
        const double hit = 1.0 - std::pow(1.0 - alpha, length / settings.unitDistance);
        expected += hit;
        measured += image.at(x, y).a;
        expectedGreen += 0.5 * hit;
        measuredGreen += image.at(x, y).g;
      }
    const double n = static_cast<double>(image.width) * image.height;
    // 4 frames of 48 * 48 * 4 subpixels, each hit with probability about 0.5.
    const double sigma = 0.5 / std::sqrt(4.0 * n * 4.0);
    EXPECT_NEAR(measured / n, expected / n, 5.0 * sigma);
    EXPECT_NEAR(measuredGreen / n, expectedGreen / n, 5.0 * 0.5 * sigma);
    EXPECT_EQ(progressive.lastStats().densityScale, 1.0);
    EXPECT_EQ(progressive.lastStats().density, "opacity");
  }
}

TEST_P(OpacityMode, TransparentAndHiddenCellsGetNoCandidates) {
  const TetMesh mesh = constantBox();
  const Scene scene(mesh.view(), "c");
  const Camera camera = cameraOnZ();
  Renderer renderer(GetParam());

  const Frame transparent = renderer.render(scene, constantTf(0.0f), camera, opacitySettings());
  EXPECT_EQ(transparent.stats.expectedCandidates, 0.0);
  EXPECT_EQ(transparent.stats.particlesGenerated, 0u);

  Camera away = camera;
  away.target = {0, 0, 10};  // looking away from the box
  const Frame hidden = renderer.render(scene, constantTf(0.5f), away, opacitySettings());
  EXPECT_EQ(hidden.stats.expectedCandidates, 0.0);
  EXPECT_EQ(hidden.stats.particlesGenerated, 0u);

  // The back tet of frontAndBackTets is transparent (scalar 0): the pair asks
  // for exactly the candidates of the front tet alone.
  const TetMesh pair = test::frontAndBackTets();
  TetMesh front = pair;
  front.tets.resize(4);
  const TransferFunction ramp({{1, 0, 0, 0}, {1, 0, 0, 0.5f}}, 0.0f, 1.0f);
  Camera both;
  both.eye = {0, 0, 10};
  both.nearPlane = 1;
  both.farPlane = 20;
  const Frame pairFrame = renderer.render(Scene(pair.view(), "s"), ramp, both, opacitySettings());
  const Frame frontFrame = renderer.render(Scene(front.view(), "s"), ramp, both, opacitySettings());
  EXPECT_GT(frontFrame.stats.expectedCandidates, 0.0);
  EXPECT_EQ(pairFrame.stats.expectedCandidates, frontFrame.stats.expectedCandidates);
}

TEST_P(OpacityMode, TheBudgetCapsTheCandidatesAndTheStatsSaySo) {
  const TetMesh mesh = constantBox();
  const Scene scene(mesh.view(), "c");
  const Camera camera = cameraOnZ();
  RenderSettings settings = opacitySettings();
  Renderer renderer(GetParam());
  const Frame free = renderer.render(scene, constantTf(0.5f), camera, settings);
  ASSERT_GT(free.stats.expectedCandidates, 3000.0);
  EXPECT_FALSE(free.stats.budgetCapped());

  settings.particleBudget = 1000;
  const Frame capped = renderer.render(scene, constantTf(0.5f), camera, settings);
  EXPECT_TRUE(capped.stats.budgetCapped());
  EXPECT_DOUBLE_EQ(capped.stats.expectedCandidates, free.stats.expectedCandidates);
  EXPECT_NEAR(capped.stats.densityScale, 1000.0 / free.stats.expectedCandidates, 1e-12);
  EXPECT_NEAR(static_cast<double>(capped.stats.particlesGenerated), 1000.0, 5.0 * 31.7);
}

PBVR_INSTANTIATE_FOR_BACKENDS(OpacityMode);

// The thinning is exact only if no candidate's density exceeds its cell's
// bound g: random cells near and far, inside and across the view, checked at
// many points each.
TEST(OpacityBound, NoCandidateInTheViewExceedsItsCellsBound) {
  std::mt19937 generator(3);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f), unit(0.0f, 1.0f);
  const TransferFunction tf = TransferFunction::preset("viridis", 0.9f);
  const detail::TfView tfView =
      detail::makeTfView(tf.table().data(), static_cast<int>(tf.table().size()), 0.0f, 1.0f);
  Camera camera;
  camera.eye = {0.3, -0.2, 4.0};
  camera.fovYDegrees = 50.0;
  camera.nearPlane = 0.2;
  camera.farPlane = 9.0;
  int tested = 0, cellsInView = 0;
  for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    camera.projection = projection;
    const detail::ProjectionView view = detail::makeProjection(camera, 300, 200);
    for (int cell = 0; cell < 300; ++cell) {
      float x[4], y[4], z[4], s[4];
      for (int k = 0; k < 4; ++k) {
        x[k] = coordinate(generator);
        y[k] = coordinate(generator);
        z[k] = coordinate(generator) + 0.5f;
        s[k] = unit(generator);
      }
      float lo = *std::min_element(s, s + 4), hi = *std::max_element(s, s + 4);
      const detail::CellInView corners = detail::cellInView(view, x, y, z);
      const double bound =
          detail::cellDensityBound(view, corners, detail::maxTfOpacity(tfView, lo, hi));
      cellsInView += bound > 0.0;
      for (int i = 0; i < 400; ++i) {
        const detail::Barycentric w =
            detail::glassnerFold(unit(generator), unit(generator), unit(generator));
        const float px = w.w0 * x[0] + w.w1 * x[1] + w.w2 * x[2] + w.w3 * x[3];
        const float py = w.w0 * y[0] + w.w1 * y[1] + w.w2 * y[2] + w.w3 * y[3];
        const float pz = w.w0 * z[0] + w.w1 * z[1] + w.w2 * z[2] + w.w3 * z[3];
        const float scalar = w.w0 * s[0] + w.w1 * s[1] + w.w2 * s[2] + w.w3 * s[3];
        const detail::Projected p = detail::projectPoint(view, px, py, pz);
        if (!p.inView) continue;
        ++tested;
        const float dx = px - view.eye[0], dy = py - view.eye[1], dz = pz - view.eye[2];
        const float distance = std::sqrt(dx * dx + dy * dy + dz * dz);
        // u just below 1: kept only if the density reaches the bound.
        const double alpha = detail::lookupTf(tfView, scalar).a;
        const double weight =
            view.orthographic ? 1.0 : distance / (double(p.depth) * p.depth * p.depth);
        ASSERT_GT(bound, 0.0) << "a visible point in a culled cell " << cell;
        ASSERT_LE(detail::unitExtinction(static_cast<float>(alpha)) * weight, bound)
            << "cell " << cell << " point " << i;
      }
    }
  }
  EXPECT_GT(tested, 10000);
  EXPECT_GT(cellsInView, 100);
}

}  // namespace
}  // namespace pbvr
