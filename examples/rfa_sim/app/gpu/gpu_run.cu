// The GPU path: the potential by GPU CG, the heat system assembled once on
// the CPU (the same assembly as the CPU path) and stepped on the GPU; the
// mesh and the rendered fields live in GPU memory, where pbvr reads them.
#include <algorithm>
#include <memory>

#include "heat_stepper.hpp"
#include "treatment.hpp"

namespace rfa::app {
namespace {

class CudaStream {
 public:
  CudaStream() { gpu::check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "stream"); }
  ~CudaStream() { cudaStreamDestroy(stream_); }
  CudaStream(const CudaStream&) = delete;
  CudaStream& operator=(const CudaStream&) = delete;
  cudaStream_t get() const { return stream_; }

 private:
  cudaStream_t stream_ = nullptr;
};

class CudaEvent {
 public:
  CudaEvent() { gpu::check(cudaEventCreateWithFlags(&event_, cudaEventDisableTiming), "event"); }
  ~CudaEvent() { cudaEventDestroy(event_); }
  CudaEvent(const CudaEvent&) = delete;
  CudaEvent& operator=(const CudaEvent&) = delete;
  cudaEvent_t get() const { return event_; }

 private:
  cudaEvent_t event_ = nullptr;
};

Potential solveOnGpu(const Mesh& mesh, const Tissue& tissue, double voltage, cudaStream_t stream) {
  gpu::GpuCg cg(stream);
  return solvePotential(mesh, tissue, voltage, cg);  // the CPU path's tolerance
}

class GpuRun : public TreatmentRun {
 public:
  GpuRun(const Mesh& mesh, const Tissue& tissue, const Treatment& treatment)
      : potential_(solveOnGpu(mesh, tissue, treatment.voltage, stream_.get())),
        stepper_(assembleHeatSystem(mesh, tissue, potential_.jouleHeat, treatment.timeStep), tissue,
                 stream_.get()),
        points_(pointsByAxis(mesh)),
        tets_(mesh.tets),
        temperatureC_(mesh.points.size() / 3),
        death_(mesh.points.size() / 3) {}

  SolveReport step() override { return stepper_.step(kHeatTolerance, kHeatMaxIterations); }
  double time() const override { return stepper_.time(); }
  double maxTemperatureK() const override { return stepper_.maxTemperature(); }
  std::vector<double> temperatureK() const override { return stepper_.temperature(); }
  std::vector<double> damage() const override { return stepper_.damage(); }
  RenderFields renderFields() override {
    stepper_.writeRenderFields(temperatureC_.data(), death_.data(), ready_.get());
    return {temperatureC_.data(), death_.data(), ready_.get()};
  }
  const float* pointsX() const override { return points_.data(); }
  const float* pointsY() const override { return points_.data() + points_.size() / 3; }
  const float* pointsZ() const override { return points_.data() + 2 * points_.size() / 3; }
  const std::int32_t* tets() const override { return tets_.data(); }
  const Potential& potential() const override { return potential_; }
  std::string solverName() const override { return "GPU Jacobi-PCG (cuSPARSE SpMV)"; }

 private:
  CudaStream stream_;
  CudaEvent ready_;
  Potential potential_;
  gpu::HeatStepper stepper_;
  gpu::DeviceArray<float> points_;
  gpu::DeviceArray<std::int32_t> tets_;
  gpu::DeviceArray<float> temperatureC_, death_;
};

}  // namespace

bool gpuAvailable() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" status
    return false;
  }
  return count > 0;
}

std::unique_ptr<TreatmentRun> makeGpuRun(const Mesh& mesh, const Tissue& tissue,
                                         const Treatment& treatment) {
  if (!gpuAvailable()) return nullptr;
  return std::make_unique<GpuRun>(mesh, tissue, treatment);
}

}  // namespace rfa::app
