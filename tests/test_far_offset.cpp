// A mesh far from the origin renders like the same mesh at the origin: its
// float points are stored relative to its centre and the camera moves with
// them (Scene::origin). Before, a mesh offset by 1e7 rendered a blank image.
#include <gtest/gtest.h>

#include <cstdint>

#include "pbvr/camera.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/reference.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

TetMesh moved(double scale, double offset) {
  TetMesh mesh = test::spxMesh();
  for (std::size_t i = 0; i < mesh.xyz.size(); ++i)
    mesh.xyz[i] = mesh.xyz[i] * scale + offset * (i % 3 == 0 ? 1.0 : i % 3 == 1 ? -0.5 : 0.25);
  return mesh;
}

double coverage(const Image& image) {
  double sum = 0.0;
  for (const Rgba& p : image.pixels) sum += p.a;
  return sum / static_cast<double>(image.pixels.size());
}

Image render(BackendKind backend, const TetMesh& mesh, Vec3* origin = nullptr,
             std::uint64_t seed = 1) {
  const Scene scene(mesh.view(), "density");
  if (origin != nullptr) *origin = scene.origin();
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  RenderSettings settings;
  settings.width = 96;
  settings.height = 72;
  settings.particleBudget = 400'000;
  settings.seed = seed;
  Renderer renderer(backend);
  return renderer
      .render(scene, tf, Camera::frame(scene.bounds(), 96.0 / 72.0, 30.0, 20.0), settings)
      .image;
}

using FarOffset = test::BackendTest;

TEST_P(FarOffset, AMeshAt1e7RendersAsAtTheOrigin) {
  const Image atOrigin = render(GetParam(), moved(1.0, 0.0));
  Vec3 origin{};
  const Image far = render(GetParam(), moved(1.0, 1e7), &origin);
  EXPECT_NEAR(origin[0], 1e7, 20.0);  // stored relative to its centre
  EXPECT_GT(coverage(atOrigin), 0.05);
  // The same particles up to float rounding of their cells' corners.
  EXPECT_EQ(compareImages(far, atOrigin).rmse, 0.0);  // the same particles
}

TEST_P(FarOffset, AMeshAt1e15RendersAsAtTheOrigin) {
  // At 1e15 a double's step is 0.125: the mesh is scaled up so that its
  // shape survives in the caller's own doubles.
  // The caller's doubles there are 0.125 apart, 1e-6 of the mesh's size:
  // its cells' volumes change by about 3e-7, which changes a cell's count
  // and with it the particles after it (at 1e7 the image is bit for bit
  // the origin's). The image differs from the origin's by less than a frame
  // of another seed does.
  const Image atOrigin = render(GetParam(), moved(1e4, 0.0));
  const Image otherSeed = render(GetParam(), moved(1e4, 0.0), nullptr, 2);
  const Image far = render(GetParam(), moved(1e4, 1e15));
  EXPECT_GT(coverage(atOrigin), 0.05);
  EXPECT_NEAR(coverage(far) / coverage(atOrigin), 1.0, 0.03);
  EXPECT_LT(compareImages(far, atOrigin).rmse, compareImages(otherSeed, atOrigin).rmse);
}

TEST(FarOffset, TheReferenceFollowsTheOriginToo) {
  for (const double offset : {0.0, 1e7}) {
    const Scene scene(moved(1.0, offset).view(), "density");
    TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
    tf.setRange(scene.scalarMin(), scene.scalarMax());
    RenderSettings settings;
    settings.width = 24;
    settings.height = 18;
    settings.density = DensityModel::OpacityCorrect;
    settings.unitDistance = 0.5;
    ReferenceSettings rays;
    rays.raysPerSide = 1;
    const Image image = renderReference(
        scene, tf, Camera::frame(scene.bounds(), 24.0 / 18.0, 30.0, 20.0), settings, rays);
    EXPECT_GT(coverage(image), 0.05) << "offset " << offset;
  }
}

PBVR_INSTANTIATE_FOR_BACKENDS(FarOffset);

}  // namespace
}  // namespace pbvr
