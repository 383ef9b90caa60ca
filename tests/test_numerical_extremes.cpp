// Numbers at the edges of float (issue 21): what is refused with a clear
// error and what renders.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/insitu.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

TEST(NumericalExtremes, ATfRangeTooNarrowForFloatIsAClearError) {
  const Scene scene(test::spxMesh().view(), "density");
  TransferFunction tf = TransferFunction::preset("rainbow");
  tf.setRange(0.0f, 1e-37f);  // 255 entries over 1e-37: 2.5e39 per unit
  RenderSettings settings;
  settings.width = settings.height = 16;
  Renderer renderer(BackendKind::Cpu);
  try {
    renderer.render(scene, tf, Camera::frame(scene.bounds(), 1.0), settings);
    ADD_FAILURE() << "a range too narrow for float was accepted";
  } catch (const InvalidArgumentError& error) {
    EXPECT_NE(std::string(error.what()).find("too narrow"), std::string::npos) << error.what();
  }
}

TEST(NumericalExtremes, ANearlyConstantInSituFieldRenders) {
  const TetMesh& mesh = test::spxMesh();
  std::vector<float> x, y, z, field;
  for (std::int64_t p = 0; p < mesh.pointCount(); ++p) {
    x.push_back(static_cast<float>(mesh.xyz[3 * p]));
    y.push_back(static_cast<float>(mesh.xyz[3 * p + 1]));
    z.push_back(static_cast<float>(mesh.xyz[3 * p + 2]));
    field.push_back(p == 0 ? 1e-40f : 0.0f);  // a range of one denormal
  }
  const std::vector<std::int32_t> tets(mesh.tets.begin(), mesh.tets.end());
  InSituContext context({.backend = BackendKind::Cpu});
  RenderSettings settings;
  settings.width = settings.height = 16;
  context.setSettings(settings);
  context.shareMesh(PointsView::separate(x.data(), y.data(), z.data(), mesh.pointCount()),
                    TetsView::of(tets.data(), mesh.cellCount()));
  context.shareField("f", ArrayView::of(field.data(), mesh.pointCount()));
  EXPECT_NO_THROW(context.render());
}

}  // namespace
}  // namespace pbvr
