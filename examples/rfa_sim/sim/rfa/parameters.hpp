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

struct Treatment {
  double voltage = 20.0;    // V on the tip, ground on the outer boundary
  double duration = 360.0;  // s
  double timeStep = 1.0;    // s (implicit Euler)
};

}  // namespace rfa
