// Arrhenius damage in the time loop against its closed form at a constant
// temperature: Omega = A exp(-Ea / (R T)) t.
#include <gtest/gtest.h>

#include <cmath>

#include "rfa/arrhenius.hpp"
#include "rfa/eigen_cg.hpp"
#include "rfa/model.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

TEST(Damage, ConstantTemperatureMatchesTheClosedForm) {
  Mesh mesh = test::structuredBox(4, 0.02);
  mesh.pointTags[mesh.pointCount() / 2] = kElectrode;  // the centre point
  // No voltage, no Joule heat: the tissue stays at T_b (initial, perfusion
  // and boundary temperature alike); 60 C makes Omega grow by about 0.29/s.
  Tissue tissue = liverTissue();
  tissue.bodyTemperature = 333.15;
  Treatment treatment;
  treatment.voltage = 0.0;
  treatment.timeStep = 0.5;
  EigenCg solver;
  Simulation sim(mesh, tissue, treatment, solver);
  for (int i = 0; i < 20; ++i) sim.step();
  EXPECT_DOUBLE_EQ(sim.time(), 10.0);
  const double rate = tissue.frequencyFactor *
                      std::exp(-tissue.activationEnergy / (kGasConstant * tissue.bodyTemperature));
  EXPECT_NEAR(rate, 0.29, 0.01);
  const std::vector<double> death = sim.deathProbability();
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    EXPECT_NEAR(sim.temperature()[i], tissue.bodyTemperature, 1e-6);
    EXPECT_NEAR(sim.damage()[i], rate * 10.0, 1e-9 * rate * 10.0);
    EXPECT_NEAR(death[i], 1.0 - std::exp(-rate * 10.0), 1e-9);
  }
}

TEST(Damage, DeathProbabilityIsOneMinusExpMinusOmega) {
  EXPECT_DOUBLE_EQ(deathProbability(0.0), 0.0);
  EXPECT_NEAR(deathProbability(1.0), 1.0 - std::exp(-1.0), 1e-16);
  EXPECT_NEAR(deathProbability(1e-12), 1e-12, 1e-24);  // expm1: no cancellation
  EXPECT_DOUBLE_EQ(damageIncrement(330.0, 2.0, 3.0, 0.0), 6.0);
}

}  // namespace
}  // namespace rfa
