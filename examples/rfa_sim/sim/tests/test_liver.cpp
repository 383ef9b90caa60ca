// The RFA geometry from gmsh, and the default treatment on a coarse mesh of
// it: a sanity check of the model against the literature's lesions.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "rfa/assembly.hpp"
#include "rfa/eigen_cg.hpp"
#include "rfa/mesher.hpp"
#include "rfa/model.hpp"

namespace rfa {
namespace {

constexpr double kZeroCelsius = 273.15;

class Liver : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    geometry_.targetTets = 20000;
    const auto start = std::chrono::steady_clock::now();
    mesh_ = meshLiverBlock(geometry_);
    std::printf("[ mesh     ] %d tets, %d points in %.2f s\n", mesh_.tetCount(), mesh_.pointCount(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  static Geometry geometry_;
  static Mesh mesh_;
};
Geometry Liver::geometry_;
Mesh Liver::mesh_;

TEST_F(Liver, MeshHasTheTargetSizeAllTagsAndTheRightVolume) {
  EXPECT_NEAR(mesh_.tetCount(), geometry_.targetTets, 0.3 * geometry_.targetTets);
  for (const PointTag tag : {kElectrode, kShaft, kVessel, kOuter}) {
    EXPECT_GT(std::count_if(mesh_.pointTags.begin(), mesh_.pointTags.end(),
                            [tag](std::uint8_t t) { return (t & tag) != 0; }),
              50)
        << "tag " << int(tag);
  }
  double volume = 0.0;
  for (std::int32_t t = 0; t < mesh_.tetCount(); ++t) {
    const double v = tetGradients(mesh_, t).signedVolume;
    ASSERT_GT(v, 0.0) << "tet " << t;
    volume += v;
  }
  // The block minus the vessel's cylinder and the needle (a cylinder with a
  // hemispherical end), all inside the block; flat facets make the mesh's
  // curved holes a little smaller than the true ones.
  const Geometry& g = geometry_;
  const double r = g.needleRadius;
  const double exact = std::pow(g.blockSize, 3) -
                       M_PI * g.vesselRadius * g.vesselRadius * g.blockSize -
                       M_PI * r * r * (g.tipDepth - r) - 2.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(volume, exact, 1e-3 * exact);
  // Electrode points lie on the needle within tipLength of its apex.
  const double apex = 0.5 * g.blockSize - g.tipDepth;
  for (std::int32_t i = 0; i < mesh_.pointCount(); ++i) {
    if (!(mesh_.pointTags[i] & kElectrode)) continue;
    const double* p = &mesh_.points[3 * i];
    EXPECT_NEAR(std::hypot(p[0], p[1], std::max(0.0, apex + r - p[2])), r, 1e-3 * r);
    EXPECT_LE(p[2], apex + g.tipLength + 1e-9);
  }
}

TEST_F(Liver, RepeatedMeshingGivesTheSameMesh) {
  const Mesh again = meshLiverBlock(geometry_);
  EXPECT_EQ(again.tetCount(), mesh_.tetCount());
  EXPECT_EQ(again.pointTags, mesh_.pointTags);
}

TEST_F(Liver, DefaultTreatmentMakesARealisticLesion) {
  const Tissue tissue = liverTissue();
  const Treatment treatment;  // the defaults: 6 minutes
  EigenCg solver;
  Simulation sim(mesh_, tissue, treatment, solver);
  const int steps = static_cast<int>(std::lround(treatment.duration / treatment.timeStep));
  int iterations = 0;
  for (int i = 0; i < steps; ++i) {
    sim.step();
    iterations += sim.lastSolve().iterations;
  }
  const std::vector<double>& t = sim.temperature();
  const auto hottest = std::max_element(t.begin(), t.end()) - t.begin();
  const double maxCelsius = t[hottest] - kZeroCelsius;
  const double lesion = volumeAbove(mesh_, sim.damage(), 1.0);  // Omega >= 1: 63 % dead
  const double diameter = std::cbrt(6.0 * lesion / M_PI);       // of the sphere that size
  const double* p = &mesh_.points[3 * hottest];
  const double apex = 0.5 * geometry_.blockSize - geometry_.tipDepth;
  std::printf(
      "[ treat    ] %.0f V, %.2f W: max %.1f C at (%.1f, %.1f, %.1f) mm, lesion %.2f cm^3"
      " (%.2f cm across), %.1f CG iterations per step\n",
      treatment.voltage, sim.potential().power, maxCelsius, 1e3 * p[0], 1e3 * p[1], 1e3 * p[2],
      1e6 * lesion, 1e2 * diameter, double(iterations) / steps);
  // Clinical single 2 cm tips: 60..105 C at the tip, lesions 1..3 cm across.
  EXPECT_GT(maxCelsius, 60.0);
  EXPECT_LT(maxCelsius, 105.0);
  EXPECT_LT(std::hypot(p[0], p[1]), geometry_.needleRadius + 2e-3);  // at the needle,
  EXPECT_GT(p[2], apex - 2e-3);                                      // along the tip
  EXPECT_LT(p[2], apex + geometry_.tipLength + 2e-3);
  EXPECT_GT(1e6 * lesion, 0.5);
  EXPECT_LT(1e6 * lesion, 15.0);
  // The vessel wall and the outer boundary stay at body temperature.
  for (std::int32_t i = 0; i < mesh_.pointCount(); ++i) {
    if (mesh_.pointTags[i] & (kVessel | kOuter)) {
      EXPECT_EQ(t[i], tissue.bodyTemperature);
    }
  }
  // The vessel, 7 mm from the needle's surface in +y, is a heat sink: the
  // lesion reaches less far towards it than away from it.
  double towards = 0.0, away = 0.0;
  for (std::int32_t i = 0; i < mesh_.pointCount(); ++i) {
    if (sim.damage()[i] < 1.0) continue;
    const double y = mesh_.points[3 * i + 1];
    towards = std::max(towards, y);
    away = std::max(away, -y);
  }
  std::printf("[ treat    ] lesion reaches %.1f mm towards the vessel, %.1f mm away\n",
              1e3 * towards, 1e3 * away);
  EXPECT_LT(towards, away);
  const EnergyBalance& e = sim.energy();
  EXPECT_LT(std::abs(e.joule - e.stored - e.perfused - e.conductedOut), 1e-4 * e.joule);
}

}  // namespace
}  // namespace rfa
