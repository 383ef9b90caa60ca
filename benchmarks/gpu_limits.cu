// pbvr benchmarks: what the GPU can do at most, for the stages of a frame
// (see README.md in this folder). Each figure is the median of 11 runs
// after a warm-up, timed with CUDA events:
//   clear        cudaMemset of the subpixel buffer (bytes written per second)
//   copy         device-to-device copy of it (bytes read + written per second)
//   atomic_rand  64-bit atomicMin at random subpixels of it (per second)
//   atomic_patch 64-bit atomicMin, 64 per 16x16 patch, as a cell's particles
//                land together (per second)
//   philox       Philox4x32-10 words drawn and reduced (draws per second):
//                the random numbers of a candidate, nothing else
//   download     the float RGBA image to pinned host memory (bytes per second)
// Usage: bench_gpu_limits [WIDTH HEIGHT LEVEL]   (default 1200 800 3)
#include <cuda_runtime.h>

#include <Random123/philox.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

namespace {

#define CHECK(call)                                                               \
  do {                                                                            \
    const cudaError_t status = (call);                                            \
    if (status != cudaSuccess) {                                                  \
      std::fprintf(stderr, "%s failed: %s\n", #call, cudaGetErrorString(status)); \
      std::exit(1);                                                               \
    }                                                                             \
  } while (0)

__device__ std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

__global__ void atomicRandom(unsigned long long* keys, std::uint64_t slots, std::uint64_t count) {
  for (std::uint64_t i = blockIdx.x * static_cast<std::uint64_t>(blockDim.x) + threadIdx.x;
       i < count; i += static_cast<std::uint64_t>(gridDim.x) * blockDim.x) {
    const std::uint64_t h = mix(i);
    atomicMin(keys + h % slots, h);
  }
}

// Consecutive threads hit one 16x16 patch 64 times, the next 64 the next patch.
__global__ void atomicPatch(unsigned long long* keys, int widthSub, int heightSub,
                            std::uint64_t count) {
  const int patchesX = widthSub / 16, patchesY = heightSub / 16;
  for (std::uint64_t i = blockIdx.x * static_cast<std::uint64_t>(blockDim.x) + threadIdx.x;
       i < count; i += static_cast<std::uint64_t>(gridDim.x) * blockDim.x) {
    const std::uint64_t patch = mix(i / 64) % static_cast<std::uint64_t>(patchesX * patchesY);
    const std::uint64_t h = mix(i);
    const std::uint64_t x = (patch % patchesX) * 16 + (h & 15);
    const std::uint64_t y = (patch / patchesX) * 16 + ((h >> 4) & 15);
    atomicMin(keys + y * widthSub + x, h);
  }
}

__global__ void philoxDraws(std::uint64_t count, unsigned long long* sink) {
  r123::Philox4x32 generator;
  const r123::Philox4x32::key_type key = {{0x12345678u, 0x9abcdef0u}};
  unsigned int acc = 0;
  for (std::uint64_t i = blockIdx.x * static_cast<std::uint64_t>(blockDim.x) + threadIdx.x;
       i < count; i += static_cast<std::uint64_t>(gridDim.x) * blockDim.x) {
    const r123::Philox4x32::ctr_type c = {
        {static_cast<unsigned>(i >> 8), static_cast<unsigned>(i), 0u, 2u << 24}};
    const r123::Philox4x32::ctr_type r = generator(c, key);
    acc ^= r[0] ^ r[1] ^ r[2] ^ r[3];
  }
  if (acc == 0x7fffffffu) atomicAdd(sink, 1ull);  // keeps the work alive
}

double medianMs(const std::function<void()>& launch) {
  cudaEvent_t start, stop;
  CHECK(cudaEventCreate(&start));
  CHECK(cudaEventCreate(&stop));
  launch();  // warm-up
  CHECK(cudaDeviceSynchronize());
  std::vector<double> times;
  for (int run = 0; run < 11; ++run) {
    CHECK(cudaEventRecord(start));
    launch();
    CHECK(cudaEventRecord(stop));
    CHECK(cudaEventSynchronize(stop));
    float ms = 0.0f;
    CHECK(cudaEventElapsedTime(&ms, start, stop));
    times.push_back(ms);
  }
  CHECK(cudaGetLastError());
  std::sort(times.begin(), times.end());
  cudaEventDestroy(start);
  cudaEventDestroy(stop);
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int width = argc > 3 ? std::atoi(argv[1]) : 1200;
  const int height = argc > 3 ? std::atoi(argv[2]) : 800;
  const int level = argc > 3 ? std::atoi(argv[3]) : 3;
  if (width <= 0 || height <= 0 || level <= 0) {
    std::fprintf(stderr, "usage: bench_gpu_limits [WIDTH HEIGHT LEVEL]\n");
    return 2;
  }
  cudaDeviceProp properties{};
  CHECK(cudaGetDeviceProperties(&properties, 0));
  const int widthSub = width * level, heightSub = height * level;
  const std::uint64_t slots = static_cast<std::uint64_t>(widthSub) * heightSub;
  const std::size_t bytes = slots * sizeof(unsigned long long);
  unsigned long long *keys = nullptr, *copy = nullptr, *sink = nullptr;
  CHECK(cudaMalloc(&keys, bytes));
  CHECK(cudaMalloc(&copy, bytes));
  CHECK(cudaMalloc(&sink, sizeof(unsigned long long)));
  const std::size_t imageBytes = static_cast<std::size_t>(width) * height * 16;
  void *image = nullptr, *host = nullptr;
  CHECK(cudaMalloc(&image, imageBytes));
  CHECK(cudaMallocHost(&host, imageBytes));
  const int blocks = properties.multiProcessorCount * 8;
  const std::uint64_t atomics = 1ull << 26, draws = 1ull << 30;

  const double clearMs = medianMs([&] { CHECK(cudaMemsetAsync(keys, 0xff, bytes)); });
  const double copyMs =
      medianMs([&] { CHECK(cudaMemcpyAsync(copy, keys, bytes, cudaMemcpyDeviceToDevice)); });
  const double randomMs = medianMs([&] { atomicRandom<<<blocks, 256>>>(keys, slots, atomics); });
  const double patchMs =
      medianMs([&] { atomicPatch<<<blocks, 256>>>(keys, widthSub, heightSub, atomics); });
  const double philoxMs = medianMs([&] { philoxDraws<<<blocks, 256>>>(draws, sink); });
  const double downloadMs =
      medianMs([&] { CHECK(cudaMemcpyAsync(host, image, imageBytes, cudaMemcpyDeviceToHost)); });

  std::printf("device,%s\nsubpixel_buffer,%dx%d level %d,%.1f MB\n", properties.name, width, height,
              level, bytes / 1e6);
  std::printf("limit,value,unit,ms\n");
  std::printf("clear,%.1f,GB/s written,%.4f\n", bytes / clearMs / 1e6, clearMs);
  std::printf("copy,%.1f,GB/s read+written,%.4f\n", 2.0 * bytes / copyMs / 1e6, copyMs);
  std::printf("atomic_rand,%.2f,G/s,%.4f\n", atomics / randomMs / 1e6, randomMs);
  std::printf("atomic_patch,%.2f,G/s,%.4f\n", atomics / patchMs / 1e6, patchMs);
  std::printf("philox,%.1f,G draws/s,%.4f\n", draws / philoxMs / 1e6, philoxMs);
  std::printf("download,%.1f,GB/s,%.4f\n", imageBytes / downloadMs / 1e6, downloadMs);
  cudaFree(keys);
  cudaFree(copy);
  cudaFree(sink);
  cudaFree(image);
  cudaFreeHost(host);
  return 0;
}
