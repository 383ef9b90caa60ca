// The RFA model's parameters: tissue, geometry, treatment. Values from the
// literature, cited where they are set (parameters.cpp).
#pragma once

namespace rfa {

struct Tissue {
  double electricalConductivity;  // sigma, S/m
  double thermalConductivity;     // k, W/(m K)
  double density;                 // rho, kg/m^3
  double heatCapacity;            // c, J/(kg K)
  double perfusionRate;           // w_b, 1/s (volume of blood per volume of tissue per second)
  double bloodDensity;            // rho_b, kg/m^3
  double bloodHeatCapacity;       // c_b, J/(kg K)
  double bodyTemperature;         // T_b, K
  double frequencyFactor;         // Arrhenius A, 1/s
  double activationEnergy;        // Arrhenius E_a, J/mol
};

/// Liver (values and sources in parameters.cpp).
Tissue liverTissue();

/// The block of liver, the needle and the vessel, in metres. The needle runs
/// along -z from the block's top face to its tip near the block's centre;
/// the vessel is a straight cylinder along x beside the tip.
struct Geometry {
  double blockSize = 0.08;        // cube edge
  double needleRadius = 0.00075;  // 17-gauge-like electrode
  double tipLength = 0.02;        // exposed (active) length at the needle's end
  double tipDepth = 0.04;         // the tip's end below the top face (block centre)
  double vesselRadius = 0.003;
  double vesselOffset = 0.01;  // vessel axis to needle axis, in y
  int targetTets = 55000;      // the mesher aims at about this many tets
};

/// The default voltage is chosen for a realistic lesion from this model:
/// with the default geometry, 6 minutes at 18 V (about 5 W) give a maximum
/// of about 89 C at the tip and a lesion (Omega >= 1) of about 4 cm^3, some
/// 2 cm across (tests/test_liver.cpp); a single 2 cm tip makes lesions of
/// 1 to 3 cm in the literature. Charring and the impedance roll-off above
/// 100 C, and sigma's rise with temperature, are not modelled, so voltages
/// that heat the tip past 100 C give no valid answer (20 V: 101 C).
struct Treatment {
  double voltage = 18.0;    // V on the tip, ground on the outer boundary
  double duration = 360.0;  // s
  double timeStep = 1.0;    // s (implicit Euler)
};

}  // namespace rfa
