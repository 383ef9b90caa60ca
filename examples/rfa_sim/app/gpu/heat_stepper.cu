#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "heat_stepper.hpp"
#include "rfa/arrhenius.hpp"

namespace rfa::gpu {
namespace {

constexpr int kThreads = 256;

int blocks(std::size_t n) {
  return static_cast<int>((n + kThreads - 1) / kThreads);
}

__global__ void addKernel(const double* load, double* rhs, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) rhs[i] += load[i];
}

// Omega += trapezoid of the Arrhenius rate over the step (the CPU model's
// rule); `bad` counts the points outside 0..150 C (NaN too), `maxima` gets max T.
__global__ void damageKernel(const double* previous, const double* current, double* damage, int n,
                             double dt, double frequencyFactor, double activationEnergy,
                             unsigned long long* bad, double* maxima) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const double t = current[i];
  if (!(t >= 273.15 && t <= 423.15)) atomicAdd(bad, 1ull);  // NaN too
  damage[i] += 0.5 * (damageIncrement(previous[i], dt, frequencyFactor, activationEnergy) +
                      damageIncrement(t, dt, frequencyFactor, activationEnergy));
  // Max of positive doubles as integers: their bit patterns order the same way.
  if (t > 0.0)
    atomicMax(reinterpret_cast<unsigned long long*>(maxima),
              static_cast<unsigned long long>(__double_as_longlong(t)));
}

__global__ void renderFieldsKernel(const double* temperature, const double* damage, int n,
                                   float* temperatureC, float* death) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  temperatureC[i] = static_cast<float>(temperature[i] - 273.15);
  death[i] = static_cast<float>(deathProbability(damage[i]));
}

}  // namespace

HeatStepper::HeatStepper(const HeatSystem& system, const Tissue& tissue, cudaStream_t stream)
    : tissue_(tissue),
      cg_(stream),
      lhs_(system.lhs),
      mass_(system.mass),
      load_(system.load),
      temperature_(std::vector<double>(system.load.size(), tissue.bodyTemperature)),
      previous_(system.load.size()),
      rhs_(system.load.size()),
      damage_(std::vector<double>(system.load.size(), 0.0)),
      counters_(2),
      timeStep_(system.timeStep) {
  // The Dirichlet points start at their fixed values (the load holds them).
  std::vector<double> start(system.load.size(), tissue.bodyTemperature);
  for (const std::int32_t point : system.dirichletPoints) start[point] = system.load[point];
  temperature_.upload(start);
}

SolveReport HeatStepper::step(double tolerance, int maxIterations) {
  const int n = static_cast<int>(load_.size());
  cudaStream_t stream = cg_.stream();
  check(cudaMemcpyAsync(previous_.data(), temperature_.data(), sizeof(double) * n,
                        cudaMemcpyDeviceToDevice, stream),
        "cudaMemcpyAsync");
  cg_.multiply(mass_, previous_.data(), rhs_.data());
  addKernel<<<blocks(n), kThreads, 0, stream>>>(load_.data(), rhs_.data(), n);
  const SolveReport report =
      cg_.solve(lhs_, rhs_.data(), temperature_.data(), tolerance, maxIterations);
  check(cudaMemsetAsync(counters_.data(), 0, 2 * sizeof(unsigned long long), stream),
        "cudaMemsetAsync");
  damageKernel<<<blocks(n), kThreads, 0, stream>>>(
      previous_.data(), temperature_.data(), damage_.data(), n, timeStep_, tissue_.frequencyFactor,
      tissue_.activationEnergy, counters_.data(), reinterpret_cast<double*>(counters_.data() + 1));
  unsigned long long host[2] = {0, 0};
  check(cudaMemcpyAsync(host, counters_.data(), sizeof host, cudaMemcpyDeviceToHost, stream),
        "cudaMemcpyAsync");
  check(cudaStreamSynchronize(stream), "the heat step");
  time_ += timeStep_;
  double maximum = 0.0;
  static_assert(sizeof maximum == sizeof host[1]);
  std::memcpy(&maximum, &host[1], sizeof maximum);
  maxTemperature_ = maximum;
  if (host[0] > 0)
    throw std::runtime_error("non-physical temperature at t = " + std::to_string(time_) +
                             " s: " + std::to_string(host[0]) + " points outside 0..150 C (max " +
                             std::to_string(maximum - 273.15) + " C)");
  return report;
}

void HeatStepper::writeRenderFields(float* temperatureC, float* deathProbability,
                                    cudaEvent_t done) {
  const int n = static_cast<int>(load_.size());
  renderFieldsKernel<<<blocks(n), kThreads, 0, cg_.stream()>>>(temperature_.data(), damage_.data(),
                                                               n, temperatureC, deathProbability);
  check(cudaEventRecord(done, cg_.stream()), "cudaEventRecord");
}

}  // namespace rfa::gpu
