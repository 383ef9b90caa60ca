// The reference renderer through its public entry point and its double-precision
// pixels: closed forms (homogeneous slabs, a ramp), a single tet against an
// independent ray caster (Moller-Trumbore + the long-double ODE), stratified
// pixel averaging, determinism, input validation and a real mesh.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "cpu/system_memory.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/reference.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "reference/reference_renderer.hpp"
#include "support/ode_reference.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

using detail::ReferencePixels;
using V3 = std::array<double, 3>;

constexpr double kTolerance = 1e-9;

/// The box [lo, hi] as 6 tets around its main diagonal, scalar = field(vertex).
TetMesh boxMesh(const V3& lo, const V3& hi, const std::function<double(const V3&)>& field) {
  TetMesh mesh;
  std::vector<double> values;
  for (int corner = 0; corner < 8; ++corner) {
    const V3 p = {corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
                  corner & 4 ? hi[2] : lo[2]};
    mesh.xyz.insert(mesh.xyz.end(), p.begin(), p.end());
    values.push_back(field(p));
  }
  mesh.tets = {0, 1, 3, 7, 0, 1, 5, 7, 0, 2, 3, 7, 0, 2, 6, 7, 0, 4, 5, 7, 0, 4, 6, 7};
  mesh.fields.push_back({"s", values});
  return mesh;
}

Camera orthoDownZ(double height) {
  Camera camera;
  camera.eye = {0.0, 0.0, 5.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.projection = Projection::Orthographic;
  camera.orthoHeight = height;
  camera.nearPlane = 0.1;
  camera.farPlane = 20.0;
  return camera;
}

TransferFunction constantTf(const Rgba& c) {
  return TransferFunction({c, c}, 0.0f, 1.0f);
}

RenderSettings smallSettings(int width, int height, DensityModel density) {
  RenderSettings s;
  s.width = width;
  s.height = height;
  s.density = density;
  s.unitDistance = 0.8;
  s.background = {0.1f, 0.2f, 0.3f, 1.0f};
  return s;
}

ReferencePixels render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                       const RenderSettings& settings, int raysPerSide = 2, int threads = 1) {
  ReferenceSettings reference;
  reference.raysPerSide = raysPerSide;
  reference.threads = threads;
  return detail::renderReferencePixels(scene, tf, camera, settings, reference, nullptr);
}

/// Every pixel equals (rgb, 1 - T) composited over the background.
void expectUniform(const ReferencePixels& image, const std::array<double, 3>& emission, double T,
                   const Rgba& bg, double tolerance) {
  const double background[3] = {bg.r, bg.g, bg.b};
  for (const auto& p : image.rgba) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(p[c], emission[c] + T * background[c], tolerance);
    ASSERT_NEAR(p[3], 1.0 - T, tolerance);
  }
}

TEST(Reference, HomogeneousSlabOpacityCorrect) {
  // Orthographic rays straight through a slab of thickness 1: T = exp(-sigma),
  // sigma = -ln(1 - alpha) / d, colour = rgb (1 - T) + bg T.
  const TetMesh mesh = boxMesh({-1, -1, -0.5}, {1, 1, 0.5}, [](const V3&) { return 0.5; });
  const Scene scene(mesh.view(), "s");
  const Rgba c{0.9f, 0.4f, 0.2f, 0.35f};
  const RenderSettings settings = smallSettings(6, 6, DensityModel::OpacityCorrect);
  const ReferencePixels image = render(scene, constantTf(c), orthoDownZ(1.0), settings);
  const double T = std::exp(std::log1p(-static_cast<double>(c.a)) / settings.unitDistance);
  expectUniform(image, {c.r * (1 - T), c.g * (1 - T), c.b * (1 - T)}, T, settings.background,
                kTolerance);
}

TEST(Reference, HomogeneousSlabPaperMode) {
  // Paper mode, orthographic: sigma = rho alpha A_sub, rho = budget / volume,
  // A_sub = (orthoHeight / (H l))^2.
  const TetMesh mesh = boxMesh({-1, -1, -0.5}, {1, 1, 0.5}, [](const V3&) { return 0.5; });
  const Scene scene(mesh.view(), "s");
  const Rgba c{0.3f, 0.8f, 0.5f, 0.6f};
  RenderSettings settings = smallSettings(6, 6, DensityModel::Paper);
  settings.subpixelLevel = 3;
  settings.particleBudget = 20000;
  const double subpixel = 1.0 / (6 * 3);
  const double sigma = 20000.0 / 4.0 * static_cast<double>(c.a) * subpixel * subpixel;
  const double T = std::exp(-sigma * 1.0);
  expectUniform(render(scene, constantTf(c), orthoDownZ(1.0), settings),
                {c.r * (1 - T), c.g * (1 - T), c.b * (1 - T)}, T, settings.background, kTolerance);
}

TEST(Reference, LinearRampThroughTheSlab) {
  // s = z + 1/2 (linear, so exactly represented by the tets), seen along -z:
  // every ray sees s fall linearly from 1 to 0; a 2-entry TF (linear alpha and
  // colour ramps) and a 17-entry one with breakpoints, against the ODE.
  const TetMesh mesh = boxMesh({-1, -1, -0.5}, {1, 1, 0.5}, [](const V3& p) { return p[2] + 0.5; });
  const Scene scene(mesh.view(), "s");
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Rgba> many(17);
  for (Rgba& e : many) e = {unit(rng), unit(rng), unit(rng), 0.8f * unit(rng)};
  for (const auto& table :
       {std::vector<Rgba>{{1.0f, 0.2f, 0.0f, 0.1f}, {0.0f, 0.5f, 1.0f, 0.7f}}, many}) {
    const TransferFunction tf(table, 0.0f, 1.0f);
    const RenderSettings settings = smallSettings(4, 4, DensityModel::OpacityCorrect);
    test::OdeMedium medium;
    medium.table = table;
    medium.scale = 1.0L / settings.unitDistance;
    medium.opacityLimit = kMaxCorrectOpacity;
    // Depth 4.5 .. 5.5 along the ray from the eye plane (t = depth).
    const test::OdeResult ode = test::odeIntegrate(medium, {{4.5L, 5.5L, 1.0L, 0.0L}});
    expectUniform(render(scene, tf, orthoDownZ(1.0), settings),
                  {static_cast<double>(ode.emission[0]), static_cast<double>(ode.emission[1]),
                   static_cast<double>(ode.emission[2])},
                  static_cast<double>(ode.transmittance), settings.background, kTolerance);
  }
}

TEST(Reference, NearPlaneInsideTheMeshClipsTheRays) {
  // Perspective camera inside a wide homogeneous slab, near plane at depth 0.25:
  // each ray integrates from depth 0.25 to the slab's back face at depth 0.8,
  // t from 0.25 / cos to 0.8 / cos.
  const TetMesh mesh = boxMesh({-8, -8, -0.5}, {8, 8, 0.5}, [](const V3&) { return 0.5; });
  const Scene scene(mesh.view(), "s");
  Camera camera;
  camera.eye = {0.0, 0.0, 0.3};
  camera.target = {0.0, 0.0, -1.0};
  camera.fovYDegrees = 60.0;
  camera.nearPlane = 0.25;
  camera.farPlane = 10.0;
  const Rgba c{0.5f, 0.5f, 1.0f, 0.4f};
  const RenderSettings settings = smallSettings(5, 4, DensityModel::OpacityCorrect);
  const ReferencePixels image = render(scene, constantTf(c), camera, settings, 2);
  const double f = 0.5 * settings.height / std::tan(std::numbers::pi / 6.0);
  const double sigma = -std::log1p(-static_cast<double>(c.a)) / settings.unitDistance;
  for (int y = 0; y < settings.height; ++y)
    for (int x = 0; x < settings.width; ++x) {
      double T = 0.0;
      for (int stratum = 0; stratum < 4; ++stratum) {
        const auto [u, v] = detail::referenceRayPosition(1, settings.width, x, y, 2, stratum);
        const double a = (u - 0.5 * settings.width) / f, b = (v - 0.5 * settings.height) / f;
        const double inverseCos = std::sqrt(1.0 + a * a + b * b);
        T += std::exp(-sigma * (0.8 - 0.25) * inverseCos) / 4.0;
      }
      const auto& p = image.rgba[static_cast<std::size_t>(y) * settings.width + x];
      EXPECT_NEAR(p[3], 1.0 - T, kTolerance);
      EXPECT_NEAR(p[2], static_cast<double>(c.b) * (1.0 - T) + settings.background.b * T,
                  kTolerance);
    }
}

/// Independent ray caster for one tet: Moller-Trumbore against its 4 faces.
struct TetHit {
  bool hit = false;
  double t0 = 0, t1 = 0, s0 = 0, s1 = 0;
};

TetHit castThroughTet(const V3& o, const V3& d, const std::array<V3, 4>& v,
                      const std::array<double, 4>& s) {
  const auto sub = [](const V3& a, const V3& b) {
    return V3{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  };
  const auto cross = [](const V3& a, const V3& b) {
    return V3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const auto dot = [](const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  TetHit out;
  int hits = 0;
  const int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& face : faces) {
    const V3 &a = v[face[0]], &b = v[face[1]], &c = v[face[2]];
    const V3 e1 = sub(b, a), e2 = sub(c, a);
    const V3 p = cross(d, e2);
    const double det = dot(e1, p);
    if (std::fabs(det) < 1e-300) continue;
    const V3 tv = sub(o, a);
    const double u = dot(tv, p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const V3 q = cross(tv, e1);
    const double w = dot(d, q) / det;
    if (w < 0.0 || u + w > 1.0) continue;
    const double t = dot(e2, q) / det;
    const double scalar = (1.0 - u - w) * s[face[0]] + u * s[face[1]] + w * s[face[2]];
    if (hits == 0) {
      out.t0 = out.t1 = t;
      out.s0 = out.s1 = scalar;
    } else if (t < out.t0) {
      out.t0 = t;
      out.s0 = scalar;
    } else if (t > out.t1) {
      out.t1 = t;
      out.s1 = scalar;
    }
    ++hits;
  }
  out.hit = hits >= 2 && out.t1 > out.t0;
  return out;
}

void expectSingleTetMatchesIndependentCaster(DensityModel density) {
  // Dyadic coordinates and scalars: exactly what the Scene's float arrays hold.
  const std::array<V3, 4> v = {V3{-0.5, -0.375, 0.25}, V3{0.625, -0.25, -0.125},
                               V3{0.125, 0.75, 0.0625}, V3{-0.125, 0.0, -0.625}};
  const std::array<double, 4> s = {0.0, 0.375, 0.875, 0.5};
  TetMesh mesh;
  for (const V3& p : v) mesh.xyz.insert(mesh.xyz.end(), p.begin(), p.end());
  mesh.tets = {0, 1, 2, 3};
  mesh.fields.push_back({"s", {s.begin(), s.end()}});
  const Scene scene(mesh.view(), "s");
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Rgba> table(8);
  for (Rgba& e : table) e = {unit(rng), unit(rng), unit(rng), unit(rng)};
  const TransferFunction tf(table, 0.0f, 0.875f);

  Camera camera;
  camera.eye = {0.5, 0.25, 4.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.up = {0.1, 1.0, 0.0};
  camera.fovYDegrees = 20.0;
  camera.nearPlane = 1.0;
  camera.farPlane = 10.0;
  RenderSettings settings = smallSettings(8, 7, density);
  settings.subpixelLevel = 2;
  settings.particleBudget = 3000;
  const int n = 2;
  const ReferencePixels image = render(scene, tf, camera, settings, n);

  // The camera, written out again: forward, right, up'; f in pixels.
  const auto normalize = [](V3 a) {
    const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return V3{a[0] / l, a[1] / l, a[2] / l};
  };
  const V3 forward = normalize({-camera.eye[0], -camera.eye[1], -camera.eye[2]});
  const V3 right = normalize({forward[1] * camera.up[2] - forward[2] * camera.up[1],
                              forward[2] * camera.up[0] - forward[0] * camera.up[2],
                              forward[0] * camera.up[1] - forward[1] * camera.up[0]});
  const V3 up = {right[1] * forward[2] - right[2] * forward[1],
                 right[2] * forward[0] - right[0] * forward[2],
                 right[0] * forward[1] - right[1] * forward[0]};
  const double f = 0.5 * settings.height / std::tan(camera.fovYDegrees * std::numbers::pi / 360.0);
  const double rho = settings.particleBudget / scene.totalVolume();

  test::OdeMedium medium;
  medium.table = table;
  medium.rangeMin = 0.0L;
  medium.rangeMax = 0.875L;
  if (density == DensityModel::OpacityCorrect) {
    medium.kind = test::OdeMedium::OpacityCorrect;
    medium.scale = 1.0L / settings.unitDistance;
    medium.opacityLimit = kMaxCorrectOpacity;
  } else {
    medium.kind = test::OdeMedium::PaperPerspective;
  }
  int hitRays = 0;
  for (int y = 0; y < settings.height; ++y)
    for (int x = 0; x < settings.width; ++x) {
      std::array<double, 4> expected{};
      for (int stratum = 0; stratum < n * n; ++stratum) {
        const auto [u, w] = detail::referenceRayPosition(1, settings.width, x, y, n, stratum);
        V3 d;
        for (int k = 0; k < 3; ++k)
          d[k] = forward[k] + right[k] * (u - 0.5 * settings.width) / f -
                 up[k] * (w - 0.5 * settings.height) / f;
        d = normalize(d);
        const double cosTheta = d[0] * forward[0] + d[1] * forward[1] + d[2] * forward[2];
        const TetHit hit = castThroughTet(camera.eye, d, v, s);
        double T = 1.0;
        std::array<double, 3> emission{};
        if (hit.hit) {
          ++hitRays;
          // Paper: sigma = rho alpha A_sub(z) cos(theta), z = t cos(theta),
          // A_sub(z) = (z / (f l))^2: rho alpha t^2 cos^3 / (f l)^2.
          const double fl = f * settings.subpixelLevel;
          if (density == DensityModel::Paper)
            medium.scale = rho * cosTheta * cosTheta * cosTheta / (fl * fl);
          const test::OdeResult ode =
              test::odeIntegrate(medium, {{hit.t0, hit.t1, hit.s0, hit.s1}});
          T = static_cast<double>(ode.transmittance);
          for (int c = 0; c < 3; ++c) emission[c] = static_cast<double>(ode.emission[c]);
        }
        const double bg[3] = {settings.background.r, settings.background.g, settings.background.b};
        for (int c = 0; c < 3; ++c) expected[c] += (emission[c] + T * bg[c]) / (n * n);
        expected[3] += (1.0 - T) / (n * n);
      }
      const auto& p = image.rgba[static_cast<std::size_t>(y) * settings.width + x];
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(p[c], expected[c], kTolerance) << "pixel " << x << "," << y << " channel " << c;
    }
  EXPECT_GT(hitRays, 40);  // the tet covers a good part of the image
}

TEST(Reference, SingleTetOpacityCorrectMatchesAnIndependentRayCaster) {
  expectSingleTetMatchesIndependentCaster(DensityModel::OpacityCorrect);
}

TEST(Reference, SingleTetPaperModePerspectiveMatchesAnIndependentRayCaster) {
  // The t^2 cos^3(theta) of the paper mode's perspective extinction.
  expectSingleTetMatchesIndependentCaster(DensityModel::Paper);
}

TEST(Reference, PixelAveragesItsStrata) {
  // A slab covering x >= 0 only; the middle column of an odd-width image is
  // split at its centre, so with 2x2 strata exactly half its rays hit.
  const TetMesh mesh = boxMesh({0, -1, -0.5}, {1, 1, 0.5}, [](const V3&) { return 0.5; });
  const Scene scene(mesh.view(), "s");
  const Rgba c{1.0f, 1.0f, 1.0f, 0.5f};
  const RenderSettings settings = smallSettings(5, 5, DensityModel::OpacityCorrect);
  const ReferencePixels image = render(scene, constantTf(c), orthoDownZ(1.0), settings, 2);
  const double T = std::exp(std::log1p(-0.5) / settings.unitDistance);
  for (int y = 0; y < 5; ++y) {
    EXPECT_NEAR(image.rgba[static_cast<std::size_t>(y) * 5 + 1][3], 0.0, kTolerance);
    EXPECT_NEAR(image.rgba[static_cast<std::size_t>(y) * 5 + 2][3], 0.5 * (1.0 - T), kTolerance);
    EXPECT_NEAR(image.rgba[static_cast<std::size_t>(y) * 5 + 2][0],
                0.5 * (1.0 - T) + 0.5 * (T * settings.background.r + settings.background.r),
                kTolerance);
    EXPECT_NEAR(image.rgba[static_cast<std::size_t>(y) * 5 + 3][3], 1.0 - T, kTolerance);
  }
}

struct SpxReference {
  Scene scene{test::spxMesh().view(), "density"};
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  RenderSettings settings;
  Camera camera;

  SpxReference(int width, int height) {
    tf.setRange(scene.scalarMin(), scene.scalarMax());
    settings.width = width;
    settings.height = height;
    settings.particleBudget = 400'000;
    camera = Camera::frame(scene.bounds(), static_cast<double>(width) / height, 30.0, 20.0);
  }
};

TEST(Reference, ImageDoesNotDependOnTheThreadCount) {
  SpxReference f(40, 32);
  const ReferencePixels one = render(f.scene, f.tf, f.camera, f.settings, 2, 1);
  for (int threads : {2, 3}) {
    const ReferencePixels other = render(f.scene, f.tf, f.camera, f.settings, 2, threads);
    EXPECT_TRUE(one.rgba == other.rgba) << threads << " threads";
  }
}

TEST(Reference, SpxImageIsFiniteAndNotBlank) {
  SpxReference f(64, 64);
  ReferenceSettings reference;
  reference.raysPerSide = 2;
  ReferenceStats stats;
  const Image image = renderReference(f.scene, f.tf, f.camera, f.settings, reference, &stats);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 64);
  double coverage = 0.0;
  for (const Rgba& p : image.pixels) {
    ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) &&
                std::isfinite(p.a));
    ASSERT_GE(p.a, 0.0f);
    ASSERT_LE(p.a, 1.0f);
    coverage += p.a;
  }
  coverage /= 64.0 * 64.0;
  EXPECT_GT(coverage, 0.05);
  EXPECT_LT(coverage, 0.95);
  EXPECT_EQ(stats.rays, 64u * 64u * 4u);
  EXPECT_GT(stats.segments, stats.rays);  // rays cross many cells
  EXPECT_GT(stats.ms, 0.0);
  // The opacity-correct model renders the same mesh as well.
  f.settings.density = DensityModel::OpacityCorrect;
  f.settings.unitDistance = 0.05 * f.scene.bounds().radius();
  const Image correct = renderReference(f.scene, f.tf, f.camera, f.settings, reference);
  double correctCoverage = 0.0;
  for (const Rgba& p : correct.pixels) correctCoverage += p.a;
  EXPECT_GT(correctCoverage / (64.0 * 64.0), 0.05);
}

TEST(Reference, ParticleRendererAgreesWithTheReferenceInPaperMode) {
  // Not an accuracy claim (the error study measures that), a check that both
  // read the camera, the subpixel level and the budget alike: the mean of 32
  // PBVR frames lands on the reference (a factor l^2 or a pixel/subpixel mix-up
  // would move the coverage by tens of percent).
  SpxReference f(64, 64);
  f.settings.subpixelLevel = 2;
  f.settings.particleBudget = 100'000;
  ReferenceSettings reference;
  reference.raysPerSide = 4;
  const Image exact = renderReference(f.scene, f.tf, f.camera, f.settings, reference);
  Renderer renderer(BackendKind::Cpu);
  const int frames = 32;
  Image mean(64, 64);
  for (int frame = 0; frame < frames; ++frame) {
    f.settings.seed = static_cast<std::uint64_t>(frame) + 1;
    const Image image = renderer.render(f.scene, f.tf, f.camera, f.settings).image;
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      mean.pixels[i].r += image.pixels[i].r / frames;
      mean.pixels[i].g += image.pixels[i].g / frames;
      mean.pixels[i].b += image.pixels[i].b / frames;
      mean.pixels[i].a += image.pixels[i].a / frames;
    }
  }
  double coverage = 0.0, exactCoverage = 0.0;
  for (std::size_t i = 0; i < mean.pixels.size(); ++i) {
    coverage += mean.pixels[i].a / 4096.0;
    exactCoverage += exact.pixels[i].a / 4096.0;
  }
  EXPECT_GT(exactCoverage, 0.1);
  EXPECT_NEAR(coverage, exactCoverage, 0.01);
  EXPECT_NEAR(compareImages(mean, exact).bias, 0.0, 0.01);
}

TEST(Reference, RejectsInvalidInput) {
  const TetMesh mesh = boxMesh({-1, -1, -0.5}, {1, 1, 0.5}, [](const V3&) { return 0.5; });
  const Scene scene(mesh.view(), "s");
  const TransferFunction tf = constantTf({1, 1, 1, 0.5f});
  const Camera camera = orthoDownZ(1.0);
  const RenderSettings good = smallSettings(4, 4, DensityModel::Paper);
  EXPECT_NO_THROW(renderReference(scene, tf, camera, good));
  for (Classification classification : {Classification::Pre, Classification::Pixel}) {
    RenderSettings s = good;
    s.classification = classification;
    EXPECT_THROW(renderReference(scene, tf, camera, s), InvalidArgumentError);
  }
  for (int raysPerSide : {0, -1, 65}) {
    ReferenceSettings r;
    r.raysPerSide = raysPerSide;
    EXPECT_THROW(renderReference(scene, tf, camera, good, r), InvalidArgumentError);
  }
  for (int threads : {-1, 1025}) {
    ReferenceSettings r;
    r.threads = threads;
    EXPECT_THROW(renderReference(scene, tf, camera, good, r), InvalidArgumentError);
  }
  RenderSettings badSize = good;
  badSize.width = 0;
  EXPECT_THROW(renderReference(scene, tf, camera, badSize), InvalidArgumentError);
  RenderSettings badDistance = good;
  badDistance.unitDistance = 0.0;
  EXPECT_THROW(renderReference(scene, tf, camera, badDistance), InvalidArgumentError);
  Camera badCamera = camera;
  badCamera.target = badCamera.eye;
  EXPECT_THROW(renderReference(scene, tf, badCamera, good), InvalidArgumentError);
  // The largest image: refused before anything is allocated where it cannot
  // fit (on a machine with 48 GiB or more it would render, for hours).
  RenderSettings huge = good;
  huge.width = huge.height = 32768;
  if (detail::physicalMemoryBytes() < 32768ull * 32768 * 48)
    EXPECT_THROW(renderReference(scene, tf, camera, huge), OutOfMemoryError);
}

}  // namespace
}  // namespace pbvr
