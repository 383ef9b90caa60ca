// Arrhenius tissue damage, shared by the CPU model and the GPU kernels.
#pragma once

#include <cmath>

#include "rfa/hd.hpp"

namespace rfa {

constexpr double kGasConstant = 8.314462618;  // J/(mol K), CODATA 2018

/// Omega's growth over dt seconds at temperature kelvin:
/// A exp(-Ea / (R T)) dt (Henriques and Moritz's model).
RFA_HD double damageIncrement(double kelvin, double dt, double frequencyFactor,
                              double activationEnergy) {
  return frequencyFactor * exp(-activationEnergy / (kGasConstant * kelvin)) * dt;
}

/// The probability of cell death for a damage integral Omega: 1 - exp(-Omega).
RFA_HD double deathProbability(double omega) {
  return -expm1(-omega);
}

}  // namespace rfa
