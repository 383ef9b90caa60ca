// A running treatment, on the CPU (rfa::Simulation with Eigen's CG) or on
// the GPU (gpu::HeatStepper): pbvr-rfa's time loop sees only this.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rfa/model.hpp"

namespace rfa::app {

/// The mesh's coordinates as float32, one array an axis (x then y then z).
std::vector<float> pointsByAxis(const Mesh& mesh);

/// The rendered fields, float32 per point, where the solver keeps them: host
/// memory on the CPU path, GPU memory on the GPU path (pbvr reads them in place).
struct RenderFields {
  const float* temperatureC = nullptr;
  const float* deathProbability = nullptr;
  void* readyEvent = nullptr;  // GPU: a cudaEvent_t recorded after they were written
};

class TreatmentRun {
 public:
  virtual ~TreatmentRun() = default;
  /// One time step (throws SolverDivergedError or std::runtime_error).
  virtual SolveReport step() = 0;
  virtual double time() const = 0;
  virtual double maxTemperatureK() const = 0;
  /// Host copies (for the lesion volume, the plot and the .vtu).
  virtual std::vector<double> temperatureK() const = 0;
  virtual std::vector<double> damage() const = 0;
  /// Writes the rendered fields from the current state and returns them.
  virtual RenderFields renderFields() = 0;
  /// The mesh for pbvr, in the same memory as the fields: float32 x, y and z
  /// as three packed arrays and int32 tets, which pbvr reads in place.
  virtual const float* pointsX() const = 0;
  virtual const float* pointsY() const = 0;
  virtual const float* pointsZ() const = 0;
  virtual const std::int32_t* tets() const = 0;
  virtual const Potential& potential() const = 0;
  virtual std::string solverName() const = 0;
};

/// The potential is solved at construction (on the path's own solver); both
/// paths stop CG at the model's kHeatTolerance and kHeatMaxIterations.
std::unique_ptr<TreatmentRun> makeCpuRun(const Mesh& mesh, const Tissue& tissue,
                                         const Treatment& treatment);
/// Null when this build has no CUDA or no GPU is present.
std::unique_ptr<TreatmentRun> makeGpuRun(const Mesh& mesh, const Tissue& tissue,
                                         const Treatment& treatment);
/// True when makeGpuRun can run here.
bool gpuAvailable();

}  // namespace rfa::app
