#include <cuda_runtime.h>

#include "solver_gpu.h"

namespace {

float *gX, *gY, *gZ, *gT, *gDt;
int* gTets;
int gPoints, gCells;
// The solver's own stream, non-blocking: it does not wait for pbvr's work on
// other streams (nor for the legacy default stream), as a solver's would not.
cudaStream_t gStream;

// Each tet's six edges exchange heat: the CPU loop's step, one thread a tet.
__global__ void exchange(const int* tets, int cells, const float* t, float* dt) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= cells) return;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const int a = tets[4 * c + i], b = tets[4 * c + j];
      const float flux = 0.01f * (t[b] - t[a]);
      atomicAdd(&dt[a], flux);
      atomicAdd(&dt[b], -flux);
    }
}

__global__ void apply(int points, float* t, float* dt) {
  const int p = blockIdx.x * blockDim.x + threadIdx.x;
  if (p >= points) return;
  t[p] += dt[p];
  dt[p] = 0.0f;
}

bool upload(float** device, const float* host, int n) {
  return cudaMalloc(device, sizeof(float) * n) == cudaSuccess &&
         cudaMemcpy(*device, host, sizeof(float) * n, cudaMemcpyHostToDevice) == cudaSuccess;
}

}  // namespace

extern "C" int solver_gpu_available(void) {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();
    return 0;
  }
  return count > 0;
}

extern "C" int solver_gpu_init(const float* x, const float* y, const float* z, const float* t,
                               const int* tets, int points, int cells) {
  gPoints = points;
  gCells = cells;
  return cudaStreamCreateWithFlags(&gStream, cudaStreamNonBlocking) == cudaSuccess &&
         upload(&gX, x, points) && upload(&gY, y, points) && upload(&gZ, z, points) &&
         upload(&gT, t, points) && cudaMalloc(&gDt, sizeof(float) * points) == cudaSuccess &&
         cudaMemset(gDt, 0, sizeof(float) * points) == cudaSuccess &&
         cudaMalloc(&gTets, sizeof(int) * 4 * cells) == cudaSuccess &&
         cudaMemcpy(gTets, tets, sizeof(int) * 4 * cells, cudaMemcpyHostToDevice) == cudaSuccess;
}

extern "C" void solver_gpu_exchange(void) {
  exchange<<<(gCells + 255) / 256, 256, 0, gStream>>>(gTets, gCells, gT, gDt);
}

extern "C" void solver_gpu_apply(void) {
  apply<<<(gPoints + 255) / 256, 256, 0, gStream>>>(gPoints, gT, gDt);
  cudaStreamSynchronize(gStream);  // the step is done: pbvr may read the field
}

extern "C" const float* solver_gpu_x(void) {
  return gX;
}
extern "C" const float* solver_gpu_y(void) {
  return gY;
}
extern "C" const float* solver_gpu_z(void) {
  return gZ;
}
extern "C" const float* solver_gpu_field(void) {
  return gT;
}
extern "C" const int* solver_gpu_tets(void) {
  return gTets;
}

extern "C" double solver_gpu_memory_used(void) {
  size_t free = 0, total = 0;
  if (cudaMemGetInfo(&free, &total) != cudaSuccess) return 0.0;
  return static_cast<double>(total - free);
}

extern "C" void solver_gpu_free(void) {
  cudaFree(gX);
  cudaFree(gY);
  cudaFree(gZ);
  cudaFree(gT);
  cudaFree(gDt);
  cudaFree(gTets);
  cudaStreamDestroy(gStream);
}
