// The RFA time loop on the GPU: the heat system (assembled once on the CPU,
// rfa::assembleHeatSystem) in GPU memory, each step a device SpMV, a PCG
// solve and the damage update, with temperature and damage never leaving the
// GPU. The rendered fields (temperature in C and the probability of cell
// death, float32) are written on the GPU too, for pbvr to read in place.
#pragma once

#include <cuda_runtime.h>

#include <memory>
#include <vector>

#include "device_array.hpp"
#include "device_cg.hpp"
#include "rfa/model.hpp"

namespace rfa::gpu {

class HeatStepper {
 public:
  /// Work goes to `stream`, the solver's.
  HeatStepper(const HeatSystem& system, const Tissue& tissue, cudaStream_t stream);

  /// One step; throws SolverDivergedError, or std::runtime_error for a
  /// non-physical temperature (as rfa::Simulation::step does).
  SolveReport step(double tolerance, int maxIterations);
  double time() const { return time_; }
  double maxTemperature() const { return maxTemperature_; }  // K, after the last step

  /// Writes the rendered fields (device float arrays of the points' count)
  /// on the solver's stream and records `done` after them.
  void writeRenderFields(float* temperatureC, float* deathProbability, cudaEvent_t done);

  std::vector<double> temperature() const { return temperature_.download(); }
  std::vector<double> damage() const { return damage_.download(); }

 private:
  Tissue tissue_;
  DeviceCg cg_;
  DeviceMatrix lhs_, mass_;
  DeviceArray<double> load_, temperature_, previous_, rhs_, damage_;
  DeviceArray<unsigned long long> counters_;  // non-physical points; max T's bits
  double timeStep_, time_ = 0.0, maxTemperature_ = 0.0;
};

}  // namespace rfa::gpu
