// The CPU backend against a straightforward serial implementation of the
// pipeline it started from: per-cell budget, every candidate of every cell in
// cell order with a plain minimum into one subpixel buffer, superimposing and
// the Gaussian. The backend reorganises the work (threads, screen tiles,
// passes) for speed; the image and the particle counts must stay bit-for-bit
// the same for every setting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "backend.hpp"
#include "core/budget.hpp"
#include "core/key.hpp"
#include "core/particle.hpp"
#include "core/superimpose.hpp"
#include "frame_plan.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct ReferenceFrame {
  Image image;
  std::uint64_t generated = 0, culled = 0, emitted = 0, projected = 0;
};

ReferenceFrame renderSerially(const Scene& scene, const detail::FramePlan& plan) {
  using namespace detail;
  const TfView tf = plan.tfView(plan.tfTable->data());
  const std::int64_t cells = scene.cellCount();
  std::vector<Rgba> vertexColor;
  if (plan.classification == kPre)
    for (const float s : scene.scalar()) vertexColor.push_back(classifyVertex(tf, s));
  const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                    plan.density};
  std::vector<double> bound(static_cast<std::size_t>(cells), 0.0);
  SceneView view{scene.px().data(),     scene.py().data(),  scene.pz().data(), scene.tets().data(),
                 scene.scalar().data(), vertexColor.data(), nullptr,           cells};
  const double* volume = scene.cellVolume().data();

  std::vector<std::uint64_t> counts(static_cast<std::size_t>(cells));
  Sum128 sum;
  for (std::int64_t c = 0; c < cells; ++c) {
    bound[c] = volume[c] > 0.0 ? cellBound(view, c, particleFrame) : 0.0;
    sum.add(fixedMean(cellMean(volume[c], bound[c], plan.candidatesPerBoundVolume)));
  }
  const double scale = plan.density == kOpacityDensity
                           ? budgetScale(fixedTotal(sum.hi, sum.lo), plan.particleBudget)
                           : 1.0;
  for (std::int64_t c = 0; c < cells; ++c)
    counts[c] = cellCandidateCount(cellMean(volume[c], bound[c], plan.candidatesPerBoundVolume),
                                   scale, plan.seed, static_cast<std::uint64_t>(c));
  view.cellBound = bound.data();

  ReferenceFrame out;
  std::vector<std::uint64_t> keys(plan.subpixelCount(), kEmptyKey);
  for (std::int64_t c = 0; c < cells; ++c) {
    const CellData cell = loadCell(view, c, plan.classification);
    out.generated += counts[c];
    if (cellCulled(cell, particleFrame)) {
      out.culled += counts[c];
      continue;
    }
    for (std::uint64_t k = 0; k < counts[c]; ++k) {
      const ParticleResult p =
          sampleParticle(cell, particleFrame, static_cast<std::uint64_t>(c), k);
      out.emitted += p.emitted;
      if (!p.inView) continue;
      ++out.projected;
      keys[p.subpixel] = std::min(keys[p.subpixel], p.key);
    }
  }

  SuperimposeView superimpose = plan.superimpose;
  superimpose.tf = tf;
  std::vector<Rgba> unfiltered(static_cast<std::size_t>(plan.width) * plan.height);
  for (int y = 0; y < plan.height; ++y)
    for (int x = 0; x < plan.width; ++x)
      unfiltered[static_cast<std::size_t>(y) * plan.width + x] =
          superimposePixel(keys.data(), superimpose, x, y);
  out.image = Image(plan.width, plan.height);
  for (int y = 0; y < plan.height; ++y)
    for (int x = 0; x < plan.width; ++x)
      out.image.at(x, y) = plan.gaussian
                               ? gaussianPixel(unfiltered.data(), plan.width, plan.height, x, y)
                               : unfiltered[static_cast<std::size_t>(y) * plan.width + x];
  return out;
}

/// The first pixel whose bits differ, or -1.
std::int64_t firstDifference(const Image& a, const Image& b) {
  if (a.pixels.size() != b.pixels.size()) return 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgba &p = a.pixels[i], &q = b.pixels[i];
    if (std::memcmp(&p, &q, sizeof(Rgba)) != 0) return static_cast<std::int64_t>(i);
  }
  return -1;
}

enum class View { Framed, Inside, Orthographic, Away };

struct BinningCase {
  std::string name;
  DensityModel density = DensityModel::Paper;
  Classification classification = Classification::Post;
  int level = 2;
  bool depthEnhancement = false;
  bool gaussian = false;
  View view = View::Framed;
  std::uint64_t budget = 300'000;
  int width = 160, height = 120;
  bool budgetBinds = false;
};

void PrintTo(const BinningCase& c, std::ostream* out) {
  *out << c.name;
}

std::vector<BinningCase> binningCases() {
  using D = DensityModel;
  using C = Classification;
  return {
      {"paper_post_l1", D::Paper, C::Post, 1},
      {"paper_post_l2", D::Paper, C::Post, 2},
      {"paper_post_l3", D::Paper, C::Post, 3},
      {"paper_post_l4", D::Paper, C::Post, 4},
      {"paper_pre_l3_depth", D::Paper, C::Pre, 3, true},
      {"paper_pixel_l2_gaussian", D::Paper, C::Pixel, 2, false, true},
      {"paper_post_l3_inside_the_mesh", D::Paper, C::Post, 3, false, false, View::Inside},
      {"paper_post_l2_odd_size", D::Paper, C::Post, 2, false, false, View::Framed, 300'000, 161,
       97},
      {"opacity_post_l1", D::OpacityCorrect, C::Post, 1, false, false, View::Framed, 300'000, 320,
       240},
      {"opacity_post_l4", D::OpacityCorrect, C::Post, 4, false, false, View::Framed, 1ull << 30},
      {"opacity_pre_l2_gaussian", D::OpacityCorrect, C::Pre, 2, false, true},
      {"opacity_pixel_l3_depth_gaussian", D::OpacityCorrect, C::Pixel, 3, true, true},
      {"opacity_post_l3_inside_the_mesh", D::OpacityCorrect, C::Post, 3, false, false, View::Inside,
       1'000'000, 160, 120, true},
      {"opacity_post_l2_orthographic", D::OpacityCorrect, C::Post, 2, false, false,
       View::Orthographic},
      {"opacity_post_l2_budget_binds", D::OpacityCorrect, C::Post, 2, false, false, View::Framed,
       60'000, 160, 120, true},
      {"opacity_post_l2_looking_away", D::OpacityCorrect, C::Post, 2, false, false, View::Away},
  };
}

struct BinningScene {
  Scene scene{test::spxMesh().view(), "density"};
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  BinningScene() { tf.setRange(scene.scalarMin(), scene.scalarMax()); }

  RenderSettings settings(const BinningCase& c) const {
    RenderSettings s;
    s.width = c.width;
    s.height = c.height;
    s.subpixelLevel = c.level;
    s.particleBudget = c.budget;
    s.density = c.density;
    s.unitDistance = 0.01 * scene.bounds().radius();
    s.classification = c.classification;
    s.depthEnhancement = c.depthEnhancement;
    s.gaussian = c.gaussian;
    s.seed = 11;
    return s;
  }

  Camera camera(const BinningCase& c) const {
    const double aspect = static_cast<double>(c.width) / c.height;
    Camera camera = Camera::frame(
        scene.bounds(), aspect, 30.0, 20.0, 30.0,
        c.view == View::Orthographic ? Projection::Orthographic : Projection::Perspective);
    if (c.view == View::Inside) {
      // A quarter of the way from the centre to the framing eye: most of the
      // mesh is behind the camera, beside the image or nearer than the near plane.
      for (int k = 0; k < 3; ++k)
        camera.eye[k] = camera.target[k] + 0.25 * (camera.eye[k] - camera.target[k]);
      camera.nearPlane = 0.02 * scene.bounds().radius();
    } else if (c.view == View::Away) {
      for (int k = 0; k < 3; ++k) camera.target[k] = 2.0 * camera.eye[k] - camera.target[k];
    }
    return camera;
  }
};

/// What Renderer::render does around the backend.
Frame renderWithBackend(detail::Backend& backend, const Scene& scene, const TransferFunction& tf,
                        const Camera& camera, const RenderSettings& settings) {
  const detail::FramePlan plan = detail::makeFramePlan(scene, tf, camera, settings);
  Frame frame;
  frame.image = Image(settings.width, settings.height);
  backend.render(scene, plan, frame);
  return frame;
}

class CpuBinning : public ::testing::TestWithParam<BinningCase> {};

TEST_P(CpuBinning, ImageAndCountsEqualTheSerialPipeline) {
  static const BinningScene s;
  const BinningCase& c = GetParam();
  RenderSettings settings = s.settings(c);
  const Camera camera = s.camera(c);
  const ReferenceFrame expected =
      renderSerially(s.scene, detail::makeFramePlan(s.scene, s.tf, camera, settings));
  if (c.view != View::Away) {
    ASSERT_GT(expected.projected, 1000u);
    ASSERT_GT(expected.generated, 40009u) << "candidates";  // several passes of either size below
  }
  // Paper mode tests the opacity first, so its emitted particles outside the
  // view are counted; opacity-correct mode projects first.
  if (c.view == View::Inside && c.density == DensityModel::Paper)
    ASSERT_GT(expected.emitted - expected.projected, 1000u);

  // The backend's own pass size (one pass here), and passes of primes that
  // split cells and generation chunks: 7919 candidates (one chunk, so one
  // thread, per pass) and 40009 (three chunks per pass, so several threads).
  // Every sampler this CPU runs, the scalar loop included: the tests force
  // each ISA, so a machine with AVX-512 checks all three whole frames.
  for (const detail::SimdIsa isa :
       {detail::SimdIsa::kScalar, detail::SimdIsa::kAvx2, detail::SimdIsa::kAvx512}) {
    if (!detail::cpuRunsSimdIsa(isa)) continue;
    for (const std::uint64_t passCandidates :
         {std::uint64_t{0}, std::uint64_t{7919}, std::uint64_t{40009}}) {
      const std::unique_ptr<detail::Backend> backend = detail::makeCpuBackend(passCandidates, isa);
      for (const int threads : {1, 2, 5}) {
        SCOPED_TRACE(
            std::string(detail::simdIsaName(isa)) + ", " + std::to_string(threads) +
            " threads, passes of " +
            (passCandidates == 0 ? std::string("any size") : std::to_string(passCandidates)));
        settings.threads = threads;
        const Frame frame = renderWithBackend(*backend, s.scene, s.tf, camera, settings);
        EXPECT_EQ(frame.stats.particlesGenerated, expected.generated);
        EXPECT_EQ(frame.stats.particlesCulled, expected.culled);
        EXPECT_EQ(frame.stats.particlesEmitted, expected.emitted);
        EXPECT_EQ(frame.stats.particlesProjected, expected.projected);
        EXPECT_EQ(frame.stats.budgetCapped(), c.budgetBinds);
        EXPECT_EQ(firstDifference(frame.image, expected.image), -1);
      }
    }
  }
}

// The backend keeps buffers and the opacity-correct bounds between frames:
// one backend through frames whose inputs change one at a time (and back)
// must render each as a fresh serial pipeline does.
TEST(CpuBinningSequence, KeptStateFollowsChangingInputs) {
  static const BinningScene s;
  GradedBoxOptions boxOptions;
  boxOptions.cubesPerAxis = 6;
  const TetMesh boxMesh = makeGradedBoxMesh(boxOptions);
  const Scene box(boxMesh.view(), "radial");
  TransferFunction viridis = TransferFunction::preset("viridis", 0.6f);
  viridis.setRange(s.scene.scalarMin(), s.scene.scalarMax());
  TransferFunction narrow = s.tf;
  narrow.setRange(s.scene.scalarMin(), 0.5f * (s.scene.scalarMin() + s.scene.scalarMax()));
  TransferFunction boxTf = TransferFunction::preset("rainbow", 0.8f);
  boxTf.setRange(box.scalarMin(), box.scalarMax());

  BinningCase base{"base", DensityModel::OpacityCorrect, Classification::Post, 2};
  const RenderSettings baseSettings = s.settings(base);
  const Camera baseCamera = s.camera(base);
  struct Step {
    const char* name;
    const Scene* scene;
    const TransferFunction* tf;
    RenderSettings settings;
    Camera camera;
  };
  std::vector<Step> steps;
  auto add = [&](const char* name, auto change) {
    Step step{name, &s.scene, &s.tf, baseSettings, baseCamera};
    change(step);
    steps.push_back(step);
  };
  add("base", [](Step&) {});
  add("another seed", [](Step& step) { step.settings.seed = 12; });
  add("another TF", [&](Step& step) { step.tf = &viridis; });
  add("another TF range", [&](Step& step) { step.tf = &narrow; });
  add("base again", [](Step&) {});
  add("another camera", [&](Step& step) {
    step.camera = Camera::frame(s.scene.bounds(), 160.0 / 120.0, 75.0, -10.0);
  });
  add("another unit distance", [](Step& step) { step.settings.unitDistance *= 3.0; });
  add("pre-classification", [](Step& step) { step.settings.classification = Classification::Pre; });
  add("paper mode", [](Step& step) { step.settings.density = DensityModel::Paper; });
  add("base after paper mode", [](Step&) {});
  add("another size", [](Step& step) {
    step.settings.width = 200;
    step.settings.subpixelLevel = 3;
  });
  add("another scene", [&](Step& step) {
    step.scene = &box;
    step.tf = &boxTf;
    step.camera = Camera::frame(box.bounds(), 160.0 / 120.0, 30.0, 20.0);
  });
  add("base after another scene", [](Step&) {});

  const std::unique_ptr<detail::Backend> backend = detail::makeCpuBackend();
  for (const Step& step : steps) {
    SCOPED_TRACE(step.name);
    const ReferenceFrame expected = renderSerially(
        *step.scene, detail::makeFramePlan(*step.scene, *step.tf, step.camera, step.settings));
    ASSERT_GT(expected.projected, 1000u);
    const Frame frame =
        renderWithBackend(*backend, *step.scene, *step.tf, step.camera, step.settings);
    EXPECT_EQ(frame.stats.particlesGenerated, expected.generated);
    EXPECT_EQ(firstDifference(frame.image, expected.image), -1);
  }
}

// 32768 x 32768 pixels at l = 16 is 2^38 subpixels, 2 TiB of keys: the
// estimate is checked before anything is allocated (the frame's own image is
// left empty here, as the backend checks before it writes it), and the
// backend renders the next frame as usual.
TEST(CpuBinningMemory, AFrameBeyondMemoryIsAnErrorNotACrash) {
  static const BinningScene s;
  const BinningCase c{"huge", DensityModel::Paper, Classification::Post, 16};
  RenderSettings huge = s.settings(c);
  huge.width = huge.height = 32768;
  const Camera camera = s.camera(c);
  const std::unique_ptr<detail::Backend> backend = detail::makeCpuBackend();
  Frame frame;
  frame.image.width = frame.image.height = 32768;
  try {
    backend->render(s.scene, detail::makeFramePlan(s.scene, s.tf, camera, huge), frame);
    ADD_FAILURE() << "no error for 2 TiB of subpixel keys";
  } catch (const OutOfMemoryError& error) {
    EXPECT_NE(std::string(error.what()).find("MiB"), std::string::npos) << error.what();
  }
  const RenderSettings normal = s.settings(c);
  const ReferenceFrame expected =
      renderSerially(s.scene, detail::makeFramePlan(s.scene, s.tf, camera, normal));
  EXPECT_EQ(firstDifference(renderWithBackend(*backend, s.scene, s.tf, camera, normal).image,
                            expected.image),
            -1);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CpuBinning, ::testing::ValuesIn(binningCases()),
                         [](const ::testing::TestParamInfo<BinningCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace pbvr
