// The in-situ path from C++: Scene's borrowed arrays and field updates, and
// InSituContext, on every backend. (The C and Fortran shells: tests/insitu/.)
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <vector>

#include "insitu/time_budget.hpp"
#include "pbvr/error.hpp"
#include "pbvr/insitu.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

bool identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

// The SPX mesh as a solver holds it: float32 coordinates in three arrays,
// int32 tets and a float field, all packed.
struct SolverArrays {
  std::vector<float> x, y, z, density;
  std::vector<std::int32_t> tets;
  explicit SolverArrays(const TetMesh& mesh) {
    for (std::int64_t p = 0; p < mesh.pointCount(); ++p) {
      x.push_back(static_cast<float>(mesh.xyz[3 * p]));
      y.push_back(static_cast<float>(mesh.xyz[3 * p + 1]));
      z.push_back(static_cast<float>(mesh.xyz[3 * p + 2]));
      density.push_back(static_cast<float>(mesh.fields[0].values[p]));
    }
    tets.assign(mesh.tets.begin(), mesh.tets.end());
  }
  std::int64_t points() const { return static_cast<std::int64_t>(x.size()); }
  std::int64_t cells() const { return static_cast<std::int64_t>(tets.size() / 4); }
  PointsView pointsView() const {
    return PointsView::separate(x.data(), y.data(), z.data(), points());
  }
  TetsView tetsView() const { return TetsView::of(tets.data(), cells()); }
  TetMeshView view() const {
    return {pointsView(), tetsView(), {{"density", ArrayView::of(density.data(), points())}}};
  }
  // New values a solver step might write.
  void advance() {
    for (std::size_t p = 0; p < density.size(); ++p)
      density[p] = 0.5f * density[p] + 0.25f * std::sin(4.0f * x[p]);
  }
};

RenderSettings smallFrame() {
  RenderSettings settings;
  settings.width = 80;
  settings.height = 60;
  settings.particleBudget = 200'000;
  return settings;
}

TEST(SceneArrays, BorrowReadsPackedFloatArraysInPlace) {
  const SolverArrays solver(test::spxMesh());
  const Scene scene(solver.view(), "density", SceneArrays::Borrow);
  EXPECT_EQ(scene.bytesConverted(), 0);
  EXPECT_EQ(scene.px().data(), solver.x.data());
  EXPECT_EQ(scene.tets().data(), solver.tets.data());
  EXPECT_EQ(scene.scalar().data(), solver.density.data());
  // Copy (the default) owns everything.
  const Scene copied(solver.view(), "density");
  EXPECT_NE(copied.px().data(), solver.x.data());
  EXPECT_EQ(copied.bytesConverted(), 16 * solver.points() + 16 * solver.cells());
}

TEST(SceneArrays, BorrowConvertsOnlyWhatTheKernelsCannotRead) {
  const TetMesh mesh = test::spxMesh();  // double, interleaved, int64
  const Scene scene(mesh.view(), "density", SceneArrays::Borrow);
  EXPECT_EQ(scene.bytesConverted(), 16 * mesh.pointCount() + 16 * mesh.cellCount());
  const SolverArrays solver(mesh);
  TetMeshView mixed = solver.view();
  mixed.tets = TetsView::of(mesh.tets.data(), mesh.cellCount());  // int64: converted
  EXPECT_EQ(Scene(mixed, "density", SceneArrays::Borrow).bytesConverted(), 16 * mesh.cellCount());
}

TEST(SceneArrays, AFieldUpdateKeepsTheMeshAndRendersAsAFreshScene) {
  SolverArrays solver(test::spxMesh());
  const Scene first(solver.view(), "density", SceneArrays::Borrow);
  solver.advance();
  const Scene updated(first,
                      FieldView{"density", ArrayView::of(solver.density.data(), solver.points())},
                      SceneArrays::Borrow);
  EXPECT_EQ(updated.meshId(), first.meshId());
  EXPECT_NE(updated.id(), first.id());
  EXPECT_EQ(updated.px().data(), first.px().data());
  EXPECT_EQ(updated.bytesConverted(), 0);
  const Scene fresh(solver.view(), "density");
  EXPECT_EQ(updated.scalarMin(), fresh.scalarMin());
  EXPECT_EQ(updated.scalarMax(), fresh.scalarMax());
  // A bad field is refused and changes nothing.
  std::vector<float> nan(solver.density);
  nan[7] = std::nanf("");
  EXPECT_THROW(Scene(first, FieldView{"d", ArrayView::of(nan.data(), solver.points())}),
               InvalidMeshError);
  EXPECT_THROW(Scene(first, FieldView{"d", ArrayView::of(nan.data(), solver.points() - 1)}),
               InvalidMeshError);
}

TEST(SceneArrays, AMeshWithoutAFieldIsNotRendered) {
  const SolverArrays solver(test::spxMesh());
  const Scene mesh(solver.pointsView(), solver.tetsView(), SceneArrays::Borrow);
  EXPECT_EQ(mesh.cellCount(), solver.cells());
  Renderer renderer(BackendKind::Cpu);
  EXPECT_THROW(
      renderer.render(mesh, TransferFunction(), Camera::frame(mesh.bounds(), 1.0), smallFrame()),
      InvalidArgumentError);
}

using InSitu = test::BackendTest;

TEST_P(InSitu, AFieldUpdateGivesTheImageOfAFreshRenderBitForBit) {
  SolverArrays solver(test::spxMesh());
  Renderer renderer(GetParam());
  const Scene first(solver.view(), "density", SceneArrays::Borrow);
  const TransferFunction tf = TransferFunction::preset("rainbow", 0.6f);
  const Camera camera = Camera::frame(first.bounds(), 80.0 / 60.0, 30.0, 20.0);
  TransferFunction ranged = tf;
  ranged.setRange(-1.0f, 1.0f);
  Frame frame = renderer.render(first, ranged, camera, smallFrame());
  if (GetParam() == BackendKind::Cuda) {
    // The first frame uploads the mesh and the field; an update only the field.
    EXPECT_GE(frame.stats.bytesUploaded,
              static_cast<std::uint64_t>(16 * solver.points() + 24 * solver.cells()));
  }
  solver.advance();
  const Scene updated(first,
                      FieldView{"density", ArrayView::of(solver.density.data(), solver.points())},
                      SceneArrays::Borrow);
  renderer.render(updated, ranged, camera, smallFrame(), frame);
  if (GetParam() == BackendKind::Cuda) {
    EXPECT_EQ(frame.stats.bytesUploaded, static_cast<std::uint64_t>(4 * solver.points()));
    EXPECT_EQ(frame.stats.bytesDownloaded, 80u * 60u * sizeof(Rgba));
  } else {
    EXPECT_EQ(frame.stats.bytesUploaded, 0u);
    EXPECT_EQ(frame.stats.bytesDownloaded, 0u);
  }
  Renderer freshRenderer(GetParam());
  const Frame expected =
      freshRenderer.render(Scene(solver.view(), "density"), ranged, camera, smallFrame());
  EXPECT_TRUE(identical(frame.image, expected.image));
}

TEST_P(InSitu, TheContextReadsPackedArraysInPlaceAndUpdatesAsAFreshRender) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam()});
  context.setSettings(smallFrame());
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  context.render();
  EXPECT_EQ(context.stats().bytesConverted, 0u);
  EXPECT_GT(context.stats().particlesProjected, 0u);
  solver.advance();
  context.updateField("density");
  const Image updated = context.render();
  EXPECT_EQ(context.stats().bytesConverted, 0u);

  InSituContext fresh({.backend = GetParam()});
  fresh.setSettings(smallFrame());
  const TetMesh doubles = [&] {
    TetMesh mesh = test::spxMesh();
    for (std::size_t p = 0; p < solver.density.size(); ++p)
      mesh.fields[0].values[p] = solver.density[p];
    return mesh;
  }();
  const TetMeshView view = doubles.view();
  fresh.shareMesh(view.points, view.tets);  // double, interleaved, int64: converted
  fresh.shareField("density", view.fields[0].values);
  EXPECT_TRUE(identical(fresh.render(), updated));
  EXPECT_EQ(fresh.stats().bytesConverted,
            static_cast<std::uint64_t>(16 * solver.points() + 16 * solver.cells()));
}

TEST_P(InSitu, ASnapshotLetsTheSolverOverwriteTheFieldAtOnce) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam(), .snapshotFields = true});
  context.setSettings(smallFrame());
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  solver.advance();
  context.updateField("density");
  const std::vector<float> rendered = solver.density;
  // The solver writes its next step before the frame runs (and during it).
  solver.advance();
  context.renderAsync();
  std::fill(solver.density.begin(), solver.density.end(), 1e30f);
  context.waitFrame();
  // The field's two copies since the last frame (shared, then updated) and
  // nothing else: the mesh is read in place.
  EXPECT_EQ(context.stats().bytesConverted, static_cast<std::uint64_t>(2 * 4 * solver.points()));

  InSituContext reference({.backend = GetParam()});
  reference.setSettings(smallFrame());
  reference.shareMesh(solver.pointsView(), solver.tetsView());
  reference.shareField("density", ArrayView::of(rendered.data(), solver.points()));
  EXPECT_TRUE(identical(reference.render(), context.image()));
}

TEST_P(InSitu, InvalidCallsChangeNothing) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam()});
  context.setSettings(smallFrame());
  EXPECT_THROW(context.render(), InvalidArgumentError);
  EXPECT_THROW(context.shareField("density", ArrayView::of(solver.density.data(), 3)),
               InvalidArgumentError);  // no mesh yet
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  const Image before = context.render();
  std::vector<std::int32_t> broken(solver.tets);
  broken[5] = -1;
  EXPECT_THROW(context.shareMesh(solver.pointsView(), TetsView::of(broken.data(), solver.cells())),
               InvalidMeshError);
  EXPECT_THROW(context.shareField("density", ArrayView::of(solver.density.data(), 3)),
               InvalidMeshError);
  EXPECT_THROW(context.selectField("none"), InvalidArgumentError);
  RenderSettings bad = smallFrame();
  bad.subpixelLevel = 0;
  EXPECT_THROW(context.setSettings(bad), InvalidArgumentError);
  EXPECT_TRUE(identical(context.render(), before));
}

TEST_P(InSitu, AnAsynchronousFrameGivesTheSynchronousImage) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam()});
  context.setSettings(smallFrame());
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  const Image synchronous = context.render();
  context.renderAsync();
  while (!context.frameReady()) std::this_thread::yield();
  context.waitFrame();
  EXPECT_TRUE(identical(context.image(), synchronous));
  EXPECT_GT(context.stats().particlesProjected, 0u);
  // A frame in flight is finished by the next call that changes the inputs.
  context.renderAsync();
  solver.advance();
  context.updateField("density");
  const Image updated = context.render();
  InSituContext fresh({.backend = GetParam()});
  fresh.setSettings(smallFrame());
  fresh.shareMesh(solver.pointsView(), solver.tetsView());
  fresh.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  EXPECT_TRUE(identical(fresh.render(), updated));
}

// A frame's time as a renderer's: a fixed cost and a cost per particle.
struct Plant {
  double fixedMs, msPerParticle;
  double operator()(std::uint64_t particles) const {
    return fixedMs + msPerParticle * static_cast<double>(particles);
  }
};

// Frames until the measured time is within the dead band of the target,
// checking that it approaches from one side without crossing (no overshoot).
int framesToSettle(detail::TimeBudgetController& controller, const Plant& plant, double target) {
  const double band = detail::TimeBudgetController::kDeadBand;
  const bool fromAbove = plant(controller.budget()) > target;
  for (int frame = 1; frame <= 50; ++frame) {
    const double ms = plant(controller.budget());
    if (std::abs(target / ms - 1.0) <= band) return frame;
    if (fromAbove)
      EXPECT_GT(ms, target * (1.0 - band)) << "overshoot below, frame " << frame;
    else
      EXPECT_LT(ms, target * (1.0 + band)) << "overshoot above, frame " << frame;
    controller.update(ms, target);
  }
  return 1000;
}

TEST(TimeBudget, SettlesWithinTenFramesWithoutOvershoot) {
  // Unlimited, the frame takes 100 ms; a fifth of it does not depend on the budget.
  const Plant plant{20.0, 80.0 / 60e6};
  detail::TimeBudgetController controller(60'000'000, 10'000);
  EXPECT_LE(framesToSettle(controller, plant, 50.0), 10);
  EXPECT_LT(controller.budget(), 60'000'000u);
  // The budget changes: settles again, down to a frame that is mostly fixed
  // cost, then back up.
  EXPECT_LE(framesToSettle(controller, plant, 25.0), 10);
  EXPECT_LE(framesToSettle(controller, plant, 60.0), 10);
}

TEST(TimeBudget, NoisyFramesStayNearTheTarget) {
  const Plant plant{5.0, 1e-6};
  detail::TimeBudgetController controller(100'000'000, 10'000);
  std::uint32_t state = 12345;
  auto noisy = [&](double ms) {  // +-5%, deterministic
    state = state * 1664525u + 1013904223u;
    return ms * (0.95 + 0.1 * (state >> 8) / double(1 << 24));
  };
  for (int frame = 0; frame < 10; ++frame)
    controller.update(noisy(plant(controller.budget())), 20.0);
  for (int frame = 0; frame < 40; ++frame) {
    const double ms = plant(controller.budget());
    EXPECT_NEAR(ms, 20.0, 2.0) << "frame " << frame;  // within 10% of the target
    controller.update(noisy(ms), 20.0);
  }
}

TEST(TimeBudget, RisesBackAndStaysWithinItsBounds) {
  const Plant plant{1.0, 1e-6};
  detail::TimeBudgetController controller(4'000'000, 10'000);
  for (int i = 0; i < 20; ++i) controller.update(plant(controller.budget()), 1.5);  // tight
  const std::uint64_t tight = controller.budget();
  EXPECT_NEAR(plant(tight), 1.5, 0.05);
  for (int i = 0; i < 20; ++i) controller.update(plant(controller.budget()), 100.0);  // loose
  EXPECT_EQ(controller.budget(), 4'000'000u);  // never above the user's budget
  for (int i = 0; i < 20; ++i) controller.update(plant(controller.budget()), 0.5);  // impossible
  EXPECT_EQ(controller.budget(), 10'000u);  // never below the minimum
}

TEST(TimeBudget, ATargetBelowTheFixedCostGoesToTheMinimumAtOnce) {
  // A 640x480 CPU frame: 23 ms of superimposing whatever the budget.
  const Plant plant{23.0, 1e-5};
  detail::TimeBudgetController controller(2'000'000, 10'000);
  int frames = 0;
  while (controller.budget() > 10'000u && frames < 20) {
    controller.update(plant(controller.budget()), 2.6);
    ++frames;
  }
  EXPECT_LE(frames, 3);  // two frames to estimate the fixed cost (halving took 8)
  EXPECT_TRUE(controller.atMinimum());
}

TEST(TimeBudget, NoiseInsideTheDeadBandLeavesTheBudget) {
  detail::TimeBudgetController controller(1'000'000, 10'000);
  for (const double ms : {10.1, 9.9, 10.15, 9.85}) controller.update(ms, 10.0);
  EXPECT_EQ(controller.budget(), 1'000'000u);
  controller.update(0.0, 10.0);  // nothing measured
  controller.update(std::nan(""), 10.0);
  EXPECT_EQ(controller.budget(), 1'000'000u);
}

TEST_P(InSitu, ATimeBudgetLowersTheParticleBudgetToMeetIt) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam()});
  RenderSettings settings = smallFrame();
  settings.width = 320;
  settings.height = 240;
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  // A frame whose particles cost most of its time, so that a third of it is
  // reachable: 8M particles take tens of ms on the CPU but 0.1 ms on an
  // H200, mostly fixed cost (launches, superimposing); there the budget grows.
  std::uint64_t budget = 4'000'000;
  double unlimited = 0.0;
  while (unlimited < 2.0 && budget < 512'000'000) {
    budget *= 2;
    settings.particleBudget = budget;
    context.setSettings(settings);
    for (int i = 0; i < 3; ++i) {
      context.render();
      unlimited = context.report().renderMs;
    }
  }
  const double target = unlimited / 3.0;
  context.setTimeBudget({.msPerFrame = target});
  std::vector<double> settled;
  for (int frame = 0; frame < 16; ++frame) {
    context.render();
    if (frame >= 10) settled.push_back(context.report().renderMs);
  }
  EXPECT_LT(context.report().particleBudget, budget / 2);
  EXPECT_EQ(context.report().targetMs, target);
  // The median of the last 6 frames, loosely: a shared 2-core machine's
  // single frame times jitter by a third.
  std::nth_element(settled.begin(), settled.begin() + 3, settled.end());
  EXPECT_NEAR(settled[3], target, 0.4 * target);

  // A share of the wall time: the target follows the solver's time.
  context.setTimeBudget({.share = 0.25});
  for (int frame = 0; frame < 3; ++frame) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the solver's step
    context.render();
  }
  const InSituFrameReport& report = context.report();
  EXPECT_GE(report.solverMs, 5.0);
  EXPECT_GE(report.intervalMs, report.solverMs);
  EXPECT_NEAR(report.targetMs, 0.25 * report.intervalMs, 1e-9);
  EXPECT_NEAR(report.share, report.frameMs / report.intervalMs, 1e-12);
  EXPECT_GE(report.frameMs, report.renderMs);
  EXPECT_THROW(context.setTimeBudget({.share = 1.0}), InvalidArgumentError);
  EXPECT_THROW(context.setTimeBudget({.msPerFrame = 5.0, .share = 0.1}), InvalidArgumentError);
  EXPECT_THROW(context.setTimeBudget({.msPerFrame = -1.0}), InvalidArgumentError);
}

// A solver step that takes `ms` of wall time (busy: a sleep's wake-up is
// coarser than the steps here).
void solverStep(double ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double, std::milli>(ms);
  while (std::chrono::steady_clock::now() < end) {
  }
}

TEST_P(InSitu, AShareBudgetSkipsFramesItsFewestParticlesCannotAfford) {
  SolverArrays solver(test::spxMesh());
  InSituContext context({.backend = GetParam()});
  RenderSettings settings = smallFrame();
  settings.width = 320;
  settings.height = 240;
  settings.particleBudget = 10'000;  // the controller's minimum: it cannot go lower
  context.setSettings(settings);
  context.shareMesh(solver.pointsView(), solver.tetsView());
  context.shareField("density", ArrayView::of(solver.density.data(), solver.points()));
  // The fastest of 5 frames, so that one slow warm-up frame does not make
  // the steps long (later frames may still run faster than these: see the
  // skip ratio below).
  double frameMs = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 5; ++i) {
    context.render();
    frameMs = std::min(frameMs, context.report().frameMs);
  }
  // Steps of half a frame: without skipping, frames would take 2/3 of the time.
  const double stepMs = 0.5 * frameMs;
  context.setTimeBudget({.share = 0.1});
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  double inRender = 0.0;
  int rendered = 0, skipped = 0, dueButSkipped = 0;
  double slowestMs = 0.0;
  for (int call = 0; call < 400; ++call) {
    solverStep(stepMs);
    const bool due = context.frameDue();
    const Image before = context.image();
    const auto callStart = Clock::now();
    context.render();
    inRender += std::chrono::duration<double, std::milli>(Clock::now() - callStart).count();
    if (context.report().skipped) {
      ++skipped;
      dueButSkipped += due;
      EXPECT_TRUE(identical(context.image(), before));  // the last frame's image
    } else {
      ++rendered;
      slowestMs = std::max(slowestMs, context.report().frameMs);
    }
  }
  const double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  EXPECT_GT(rendered, 3);
  // About 17 of 18 calls on an idle machine; under ASan beside other tests
  // the frames after the first 5 ran faster than those and 310 of 400 skipped.
  EXPECT_GT(skipped, 2 * rendered);
  EXPECT_EQ(context.report().skippedCalls, static_cast<std::uint64_t>(skipped));
  EXPECT_EQ(dueButSkipped, 0);  // frameDue() foretells each skip
  // The renderer's share of the wall time, loosely (a shared 2-core
  // machine's frames jitter): about 0.1, where 0.67 without skipping.
  EXPECT_LT(inRender / wall, 0.2) << rendered << " frames, " << skipped << " skipped";
  EXPECT_EQ(context.report().particleBudget, 10'000u);

  // A solver slow enough for the share: every call renders (steps of 3 of the
  // slowest frames yet, so that a loaded machine's jitter does not skip one).
  context.setTimeBudget({.share = 0.5});
  for (int call = 0; call < 4; ++call) {
    solverStep(3.0 * slowestMs);
    EXPECT_TRUE(context.frameDue());
    context.render();
    EXPECT_FALSE(context.report().skipped);
  }
  EXPECT_EQ(context.report().skippedCalls, 0u);
}

PBVR_INSTANTIATE_FOR_BACKENDS(InSitu);

}  // namespace
}  // namespace pbvr
