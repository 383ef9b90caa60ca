// The GPU path against the CPU path: the same mesh and treatment give the
// same temperatures and damage to within the solvers' tolerance. CUDA
// builds run it on the GPU machine; elsewhere it is skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#if RFA_HAVE_CUDA
#include <cuda_runtime.h>
#endif

#include "rfa/parameters.hpp"
#include "support/structured_box.hpp"
#include "treatment.hpp"

namespace rfa::app {
namespace {

// A 3 cm cube (12^3 cells) with the points within 2 mm of its centre as the
// electrode: a small problem with a real hot spot.
Mesh electrodeBox() {
  Mesh mesh = test::structuredBox(12, 0.03);
  for (std::int32_t p = 0; p < mesh.pointCount(); ++p) {
    const double* x = &mesh.points[3 * p];
    if (std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) < 0.002) mesh.pointTags[p] = kElectrode;
  }
  return mesh;
}

double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b,
                             double offset) {
  double scale = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(a[i] - offset));
    difference = std::max(difference, std::abs(a[i] - b[i]));
  }
  return difference / scale;
}

TEST(GpuAgreement, TemperatureAndDamageMatchTheCpuPath) {
  if (!gpuAvailable()) GTEST_SKIP() << "no GPU here";
  const Mesh mesh = electrodeBox();
  const Tissue tissue = liverTissue();
  Treatment treatment;
  treatment.voltage = 20.0;
  treatment.timeStep = 1.0;
  auto cpu = makeCpuRun(mesh, tissue, treatment);
  auto gpu = makeGpuRun(mesh, tissue, treatment);
  ASSERT_TRUE(gpu);
  EXPECT_NEAR(gpu->potential().power, cpu->potential().power, 1e-6 * cpu->potential().power);
  for (int step = 0; step < 20; ++step) {
    cpu->step();
    gpu->step();
  }
  const std::vector<double> tCpu = cpu->temperatureK(), tGpu = gpu->temperatureK();
  ASSERT_EQ(tCpu.size(), tGpu.size());
  // Both solves stop at a relative residual of about 1e-8 of different
  // iterates (different preconditioners, rounding orders): 1e-5 of the
  // temperature rise bounds their difference with a wide margin.
  EXPECT_LT(maxRelativeDifference(tCpu, tGpu, tissue.bodyTemperature), 1e-5);
  EXPECT_GT(*std::max_element(tGpu.begin(), tGpu.end()), tissue.bodyTemperature + 10.0);
  EXPECT_NEAR(gpu->maxTemperatureK(), cpu->maxTemperatureK(), 1e-4);
  EXPECT_LT(maxRelativeDifference(cpu->damage(), gpu->damage(), 0.0), 1e-4);
}

#if RFA_HAVE_CUDA
TEST(GpuAgreement, RenderFieldsLiveInGpuMemory) {
  if (!gpuAvailable()) GTEST_SKIP() << "no GPU here";
  const Mesh mesh = electrodeBox();
  auto gpu = makeGpuRun(mesh, liverTissue(), Treatment{});
  ASSERT_TRUE(gpu);
  gpu->step();
  const RenderFields fields = gpu->renderFields();
  cudaPointerAttributes attributes{};
  ASSERT_EQ(cudaPointerGetAttributes(&attributes, fields.deathProbability), cudaSuccess);
  EXPECT_EQ(attributes.type, cudaMemoryTypeDevice);
  ASSERT_EQ(cudaPointerGetAttributes(&attributes, gpu->pointsX()), cudaSuccess);
  EXPECT_EQ(attributes.type, cudaMemoryTypeDevice);
  EXPECT_NE(fields.readyEvent, nullptr);
}
#endif

}  // namespace
}  // namespace rfa::app
