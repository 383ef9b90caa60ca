// Frames as subpixel keys (pbvr/keys.hpp): renderKeys + superimposeKeys give
// render's image, and a mesh cut into subdomains, rendered part by part with
// the whole mesh's totals and min-composited, gives the whole mesh's image
// bit for bit (what pbvr/mpi.hpp does over ranks; tests/mpi runs it there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/keys.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr {
namespace {

bool sameBits(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

/// Cells with `keep(c)` as a mesh of their own, and their global ids.
template <typename Keep>
TetMesh part(const TetMesh& mesh, Keep keep, std::vector<std::int64_t>& ids) {
  TetMesh out;
  for (const auto& field : mesh.fields) out.fields.push_back({field.name, {}});
  std::unordered_map<std::int64_t, std::int64_t> local;
  for (std::int64_t c = 0; c < mesh.cellCount(); ++c) {
    if (!keep(c)) continue;
    ids.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t p = mesh.tets[static_cast<std::size_t>(4 * c + k)];
      auto [it, added] = local.emplace(p, out.pointCount());
      if (added) {
        for (int d = 0; d < 3; ++d)
          out.xyz.push_back(mesh.xyz[static_cast<std::size_t>(3 * p + d)]);
        for (std::size_t f = 0; f < mesh.fields.size(); ++f)
          out.fields[f].values.push_back(mesh.fields[f].values[static_cast<std::size_t>(p)]);
      }
      out.tets.push_back(it->second);
    }
  }
  return out;
}

struct BoxSetup {
  TetMesh mesh;
  Scene whole;
  TransferFunction tf = TransferFunction::preset("rainbow", 0.6f);
  Camera camera;
  RenderSettings settings;
  static TetMesh box() {
    GradedBoxOptions options;
    options.cubesPerAxis = 6;
    options.volumeDecades = 2.0;
    return makeGradedBoxMesh(options);
  }
  BoxSetup() : mesh(box()), whole(mesh.view(), "radial") {
    tf.setRange(whole.scalarMin(), whole.scalarMax());
    camera = Camera::frame(whole.bounds(), 1.0, 30.0, 20.0);
    settings.width = 40;
    settings.height = 30;
    settings.particleBudget = 80'000;
    settings.threads = 2;
  }
};

struct Density : ::testing::TestWithParam<DensityModel> {};

TEST_P(Density, KeysSuperimposedAreTheFrame) {
  BoxSetup s;
  s.settings.density = GetParam();
  s.settings.unitDistance = 0.3;
  Renderer renderer(BackendKind::Cpu);
  for (bool gaussian : {false, true}) {
    s.settings.gaussian = gaussian;
    const Image image = renderer.render(s.whole, s.tf, s.camera, s.settings).image;
    DomainTotals domain;
    domain.totalVolume = s.whole.totalVolume();
    domain.expectedCandidates =
        renderer.expectedCandidates(s.whole, s.tf, s.camera, s.settings, domain);
    KeyFrame keys;
    renderer.renderKeys(s.whole, s.tf, s.camera, s.settings, domain, keys);
    ASSERT_EQ(keys.keys.size(), 40u * 3 * 30 * 3);
    // A tile is marked exactly when it holds a key.
    std::vector<std::uint8_t> touched(keys.touched.size(), 0);
    for (int y = 0; y < keys.heightSub(); ++y)
      for (int x = 0; x < keys.widthSub(); ++x)
        if (keys.keys[static_cast<std::size_t>(y) * keys.widthSub() + x] != kEmptySubpixelKey)
          touched[static_cast<std::size_t>(y / KeyFrame::kTileSize) * keys.tilesX() +
                  x / KeyFrame::kTileSize] = 1;
    EXPECT_EQ(touched, keys.touched);
    Image out;
    renderer.superimposeKeys(keys.keys, {0, 0, 40, 30}, s.whole, s.tf, s.camera, s.settings, out);
    EXPECT_TRUE(sameBits(out, image)) << "gaussian " << gaussian;
  }
}

TEST_P(Density, SubdomainsCompositedByMinimumAreTheWholeMesh) {
  BoxSetup s;
  s.settings.density = GetParam();
  s.settings.unitDistance = 0.3;
  s.settings.particleBudget = GetParam() == DensityModel::OpacityCorrect ? 10'000 : 80'000;
  s.settings.depthEnhancement = true;
  Renderer renderer(BackendKind::Cpu);
  const Frame frame = renderer.render(s.whole, s.tf, s.camera, s.settings);
  if (GetParam() == DensityModel::OpacityCorrect) ASSERT_LT(frame.stats.densityScale, 1.0);
  // Three parts of scattered cells.
  std::vector<std::vector<std::int64_t>> ids(3);
  std::vector<TetMesh> meshes;
  for (int r = 0; r < 3; ++r)
    meshes.push_back(part(
        s.mesh, [r](std::int64_t c) { return (c * 7919) % 3 == r; }, ids[r]));
  std::vector<Scene> parts;
  ExactSum volume;
  for (int r = 0; r < 3; ++r) {
    parts.emplace_back(meshes[r].view(), "radial", Subdomain{ids[r], 0, s.whole.bounds()});
    volume.add(parts.back().volumeSum());
  }
  DomainTotals domain;
  domain.totalVolume = volume.value();
  EXPECT_EQ(domain.totalVolume, s.whole.totalVolume());
  std::vector<Renderer> renderers;
  for (int r = 0; r < 3; ++r) {
    renderers.emplace_back(BackendKind::Cpu);
    domain.expectedCandidates.add(
        renderers[r].expectedCandidates(parts[r], s.tf, s.camera, s.settings, domain));
  }
  std::vector<std::uint64_t> minima(40u * 3 * 30 * 3, kEmptySubpixelKey);
  for (int r = 0; r < 3; ++r) {
    KeyFrame keys;
    renderers[r].renderKeys(parts[r], s.tf, s.camera, s.settings, domain, keys);
    for (std::size_t k = 0; k < minima.size(); ++k) minima[k] = std::min(minima[k], keys.keys[k]);
  }
  Image out;
  renderer.superimposeKeys(minima, {0, 0, 40, 30}, parts[0], s.tf, s.camera, s.settings, out);
  EXPECT_TRUE(sameBits(out, frame.image));
}

INSTANTIATE_TEST_SUITE_P(Keys, Density,
                         ::testing::Values(DensityModel::Paper, DensityModel::OpacityCorrect));

TEST(Keys, BadSubdomainsAndRectanglesAreClearErrors) {
  BoxSetup s;
  const std::vector<std::int64_t> tooFew = {0, 1};
  EXPECT_THROW(Scene(s.mesh.view(), "radial", Subdomain{tooFew, 0, s.whole.bounds()}),
               InvalidArgumentError);
  std::vector<std::int64_t> negative(static_cast<std::size_t>(s.mesh.cellCount()), 0);
  negative[5] = -1;
  EXPECT_THROW(Scene(s.mesh.view(), "radial", Subdomain{negative, 0, s.whole.bounds()}),
               InvalidArgumentError);
  Bounds small = s.whole.bounds();
  small.max[0] *= 0.5;
  EXPECT_THROW(Scene(s.mesh.view(), "radial", Subdomain{{}, 0, small}), InvalidArgumentError);
  Renderer renderer(BackendKind::Cpu);
  Image out;
  const std::vector<std::uint64_t> keys(9, kEmptySubpixelKey);
  EXPECT_THROW(
      renderer.superimposeKeys(keys, {39, 0, 2, 1}, s.whole, s.tf, s.camera, s.settings, out),
      InvalidArgumentError);
  EXPECT_THROW(
      renderer.superimposeKeys(keys, {0, 0, 2, 1}, s.whole, s.tf, s.camera, s.settings, out),
      InvalidArgumentError);
  KeyFrame frame;
  EXPECT_THROW(renderer.renderKeys(s.whole, s.tf, s.camera, s.settings, DomainTotals{}, frame),
               InvalidArgumentError);
}

}  // namespace
}  // namespace pbvr
