#include "rfa/parameters.hpp"

namespace rfa {

// The tissue and blood values are the set used throughout the RF ablation
// modelling literature, as tabulated by I. A. Chang and U. D. Nguyen,
// "Thermal modeling of lesion growth with radiofrequency ablation devices",
// BioMedical Engineering OnLine 3:27 (2004), Table 1 (and I. A. Chang,
// BioMed. Eng. OnLine 2:12, 2003). The thermal properties lie within the
// ranges compiled by F. A. Duck, "Physical Properties of Tissue" (Academic
// Press, 1990). sigma is the value near 500 kHz at body temperature; its rise
// with temperature (about 2 %/K) is not modelled, so sigma stays constant.
// The Arrhenius pair for liver is the one Chang and Nguyen use, which they
// attribute to S. L. Jacques et al. (IEEE J. Sel. Top. Quantum Electron. 2,
// 1996); the model itself is Henriques and Moritz's (Am. J. Pathol. 23, 1947).
Tissue liverTissue() {
  Tissue t{};
  t.electricalConductivity = 0.333;  // S/m
  t.thermalConductivity = 0.512;     // W/(m K)
  t.density = 1060.0;                // kg/m^3
  t.heatCapacity = 3600.0;           // J/(kg K)
  t.perfusionRate = 6.4e-3;          // 1/s
  t.bloodDensity = 1000.0;           // kg/m^3
  t.bloodHeatCapacity = 4180.0;      // J/(kg K)
  t.bodyTemperature = 310.15;        // K (37 C)
  t.frequencyFactor = 7.39e39;       // 1/s
  t.activationEnergy = 2.577e5;      // J/mol
  return t;
}

}  // namespace rfa
