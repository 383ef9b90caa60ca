// pbvr: the CUDA backend: the core functions launched as kernels.
//
// Thread mapping for particle generation: one thread per particle, in a
// persistent grid-stride loop over blocks of consecutive particles, and each
// thread finds its cell by binary search in the prefix sum of the per-cell
// counts. One thread per cell looping over
// its particles would leave a warp waiting for its largest cell, and real
// meshes have cell volumes (hence counts) spread over orders of magnitude; with
// one thread per particle every warp does the same amount of work, and the
// threads of a warp mostly share a cell, so its corners come from L1/L2.
#include <cuda_runtime.h>

#include <cub/device/device_scan.cuh>

#include <chrono>
#include <string>
#include <vector>

#include "backend.hpp"
#include "core/budget.hpp"
#include "core/key.hpp"
#include "core/particle.hpp"
#include "core/superimpose.hpp"
#include "cpu/parallel_for.hpp"
#include "cuda/cuda_check.hpp"
#include "cuda/device_buffer.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

constexpr int kBlock = 256;
constexpr int kCopyThreads = 4;

__global__ void budgetKernel(const double* volume, double particlesPerVolume, std::uint64_t seed,
                             std::int64_t cells, std::uint64_t* counts) {
  for (std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x; c < cells;
       c += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    counts[c] =
        cellParticleCount(volume[c] * particlesPerVolume, seed, static_cast<std::uint64_t>(c));
}

/// Opacity-correct mode, first pass: each cell's density bound, and the exact
/// fixed-point sum of the cell means (sum[0] = high word, sum[1] = low word).
__global__ void boundKernel(SceneView scene, ParticleFrame frame, const double* volume,
                            double candidatesPerBoundVolume, double* bound,
                            unsigned long long* sum) {
  Sum128 local;
  for (std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       c < scene.cellCount; c += static_cast<std::int64_t>(gridDim.x) * blockDim.x) {
    const double b = volume[c] > 0.0 ? opacityCellBound(scene, c, frame) : 0.0;
    bound[c] = b;
    local.add(fixedMean(opacityCellMean(volume[c], b, candidatesPerBoundVolume)));
  }
  if (local.lo != 0) {
    const unsigned long long before = atomicAdd(&sum[1], local.lo);
    if (before + local.lo < before) atomicAdd(&sum[0], 1ull);
  }
  if (local.hi != 0) atomicAdd(&sum[0], local.hi);
}

/// Opacity-correct mode, second pass: Poisson counts at the scaled means.
__global__ void opacityCountKernel(const double* volume, const double* bound,
                                   double candidatesPerBoundVolume, const unsigned long long* sum,
                                   std::uint64_t budget, std::uint64_t seed, std::int64_t cells,
                                   std::uint64_t* counts) {
  const double scale = budgetScale(fixedTotal(sum[0], sum[1]), budget);
  for (std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x; c < cells;
       c += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    counts[c] = poissonCount(opacityCellMean(volume[c], bound[c], candidatesPerBoundVolume) * scale,
                             seed, static_cast<std::uint64_t>(c));
}

__global__ void classifyKernel(TfView tf, const float* scalar, std::int64_t points, Rgba* color) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    color[p] = classifyVertex(tf, scalar[p]);
}

/// offsets[c] = first particle of cell c; offsets[cells] = total. Returns the
/// largest c in [lo, hi] with offsets[c] <= particle (the cell that holds it).
__device__ std::int64_t findCell(const std::uint64_t* offsets, std::int64_t lo, std::int64_t hi,
                                 std::uint64_t particle) {
  while (lo < hi) {
    const std::int64_t mid = (lo + hi + 1) / 2;
    if (offsets[mid] <= particle)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

__device__ void addWarpSum(unsigned long long value, unsigned long long* target) {
  for (int offset = 16; offset > 0; offset /= 2)
    value += __shfl_down_sync(0xffffffffu, value, offset);
  if ((threadIdx.x & 31) == 0 && value != 0) atomicAdd(target, value);
}

/// counters[0] = emitted, counters[1] = projected.
__global__ void generateKernel(SceneView scene, ParticleFrame frame, const std::uint64_t* offsets,
                               std::uint64_t* keys, unsigned long long* counters) {
  const std::uint64_t total = offsets[scene.cellCount];
  const std::uint64_t stride = static_cast<std::uint64_t>(gridDim.x) * blockDim.x;
  unsigned long long emitted = 0, projected = 0;
  // A block's consecutive particles span few cells: two threads find the
  // cells of the first and the last, and every thread then searches only
  // between them (a few steps instead of log2(cells) dependent loads).
  __shared__ std::int64_t blockCells[2];
  for (std::uint64_t base = blockIdx.x * static_cast<std::uint64_t>(blockDim.x); base < total;
       base += stride) {
    if (threadIdx.x < 2) {
      const std::uint64_t last = base + blockDim.x - 1 < total ? base + blockDim.x - 1 : total - 1;
      blockCells[threadIdx.x] =
          findCell(offsets, 0, scene.cellCount - 1, threadIdx.x == 0 ? base : last);
    }
    __syncthreads();
    const std::uint64_t particle = base + threadIdx.x;
    if (particle < total) {
      const std::int64_t cell = findCell(offsets, blockCells[0], blockCells[1], particle);
      const CellData data = loadCell(scene, cell, frame.classification, frame.density);
      const ParticleResult p =
          sampleParticle(data, frame, static_cast<std::uint64_t>(cell), particle - offsets[cell]);
      emitted += p.emitted;
      if (p.inView) {
        ++projected;
        atomicMin(reinterpret_cast<unsigned long long*>(keys + p.subpixel),
                  static_cast<unsigned long long>(p.key));
      }
    }
    __syncthreads();  // blockCells is rewritten in the next iteration
  }
  addWarpSum(emitted, &counters[0]);
  addWarpSum(projected, &counters[1]);
}

__global__ void superimposeKernel(const std::uint64_t* keys, SuperimposeView view, Rgba* image) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x;
  const int y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= view.width || y >= view.height) return;
  image[static_cast<std::uint64_t>(y) * view.width + x] = superimposePixel(keys, view, x, y);
}

__global__ void gaussianKernel(const Rgba* input, int width, int height, Rgba* output) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x;
  const int y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= width || y >= height) return;
  output[static_cast<std::uint64_t>(y) * width + x] = gaussianPixel(input, width, height, x, y);
}

std::string mib(std::size_t bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

class CudaBackend final : public Backend {
 public:
  CudaBackend() {
    PBVR_CUDA_CHECK(cudaGetDevice(&device_));
    PBVR_CUDA_CHECK(cudaGetDeviceProperties(&properties_, device_));
    // A build for other architectures has no code for this GPU: say so now,
    // not at the first launch, so that Auto can fall back to the CPU.
    cudaFuncAttributes attributes{};
    if (const cudaError_t status = cudaFuncGetAttributes(&attributes, generateKernel);
        status != cudaSuccess) {
      cudaGetLastError();
      throw BackendUnavailableError(std::string("the CUDA backend has no code for this GPU (") +
                                    properties_.name + ", compute capability " +
                                    std::to_string(properties_.major) + "." +
                                    std::to_string(properties_.minor) +
                                    "); rebuild with CMAKE_CUDA_ARCHITECTURES including it (" +
                                    cudaGetErrorString(status) + ")");
    }
    // The solver that shares the GPU keeps priority: render on the lowest.
    int leastPriority = 0, greatestPriority = 0;
    PBVR_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&leastPriority, &greatestPriority));
    PBVR_CUDA_CHECK(cudaStreamCreateWithPriority(&stream_, cudaStreamNonBlocking, leastPriority));
    for (cudaEvent_t& event : events_) PBVR_CUDA_CHECK(cudaEventCreate(&event));
  }
  ~CudaBackend() override {
    for (cudaEvent_t event : events_) cudaEventDestroy(event);
    if (hostImage_ != nullptr) cudaFreeHost(hostImage_);
    cudaStreamDestroy(stream_);
  }

  BackendKind kind() const override { return BackendKind::Cuda; }

  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    frame.stats.device = properties_.name;
    const std::int64_t cells = scene.cellCount();
    const std::int64_t points = scene.pointCount();
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    const bool upload = scene.id() != uploadedScene_;
    reserveAll(scene, plan, upload);

    std::vector<const char*> stageNames;
    int eventIndex = 0;
    auto mark = [&](const char* stage) {
      if (stage != nullptr) stageNames.push_back(stage);
      PBVR_CUDA_CHECK(cudaEventRecord(events_[eventIndex++], stream_));
    };
    mark(nullptr);

    if (upload) {
      copyToDevice(px_, scene.px());
      copyToDevice(py_, scene.py());
      copyToDevice(pz_, scene.pz());
      copyToDevice(scalar_, scene.scalar());
      copyToDevice(tets_, scene.tets());
      copyToDevice(volume_, scene.cellVolume());
      uploadedScene_ = scene.id();
      mark("upload");
    }
    copyToDevice(tf_, *plan.tfTable);
    const TfView tf = plan.tfView(tf_.data());
    const int gridCells = blocksFor(cells);

    if (plan.classification == kPre) {
      classifyKernel<<<blocksFor(points), kBlock, 0, stream_>>>(tf, scalar_.data(), points,
                                                                vertexColor_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      mark("classify");
    }

    const SceneView view{px_.data(),     py_.data(),          pz_.data(),        tets_.data(),
                         scalar_.data(), vertexColor_.data(), cellBound_.data(), cells};
    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    // counters_: emitted, projected, and the opacity mode's 128-bit mean sum.
    PBVR_CUDA_CHECK(cudaMemsetAsync(counters_.data(), 0, 4 * sizeof(unsigned long long), stream_));
    if (plan.density == kOpacityDensity) {
      boundKernel<<<gridCells, kBlock, 0, stream_>>>(view, particleFrame, volume_.data(),
                                                     plan.candidatesPerBoundVolume,
                                                     cellBound_.data(), counters_.data() + 2);
      PBVR_CUDA_CHECK(cudaGetLastError());
      opacityCountKernel<<<gridCells, kBlock, 0, stream_>>>(
          volume_.data(), cellBound_.data(), plan.candidatesPerBoundVolume, counters_.data() + 2,
          plan.particleBudget, plan.seed, cells, counts_.data());
    } else {
      budgetKernel<<<gridCells, kBlock, 0, stream_>>>(volume_.data(), plan.particlesPerVolume,
                                                      plan.seed, cells, counts_.data());
    }
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("budget");

    PBVR_CUDA_CHECK(cudaMemsetAsync(offsets_.data(), 0, sizeof(std::uint64_t), stream_));
    std::size_t scanBytes = scanBytes_;
    PBVR_CUDA_CHECK(cub::DeviceScan::InclusiveSum(scanTemp_.data(), scanBytes, counts_.data(),
                                                  offsets_.data() + 1, cells, stream_));
    mark("scan");

    PBVR_CUDA_CHECK(cudaMemsetAsync(keys_.data(), 0xff,
                                    plan.subpixelCount() * sizeof(std::uint64_t),
                                    stream_));  // all bits set = kEmptyKey
    mark("clear");

    generateKernel<<<persistentBlocks(), kBlock, 0, stream_>>>(view, particleFrame, offsets_.data(),
                                                               keys_.data(), counters_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("generate");

    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    const dim3 block2d(16, 16);
    const dim3 grid2d((plan.width + 15) / 16, (plan.height + 15) / 16);
    superimposeKernel<<<grid2d, block2d, 0, stream_>>>(
        keys_.data(), superimpose, plan.gaussian ? unfiltered_.data() : image_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("superimpose");
    if (plan.gaussian) {
      gaussianKernel<<<grid2d, block2d, 0, stream_>>>(unfiltered_.data(), plan.width, plan.height,
                                                      image_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      mark("gaussian");
    }

    PBVR_CUDA_CHECK(cudaMemcpyAsync(hostImage_, image_.data(), pixels * sizeof(Rgba),
                                    cudaMemcpyDeviceToHost, stream_));
    std::uint64_t totals[5];  // generated, emitted, projected, mean sum (high, low)
    PBVR_CUDA_CHECK(cudaMemcpyAsync(&totals[0], offsets_.data() + cells, sizeof(std::uint64_t),
                                    cudaMemcpyDeviceToHost, stream_));
    PBVR_CUDA_CHECK(cudaMemcpyAsync(&totals[1], counters_.data(), 4 * sizeof(unsigned long long),
                                    cudaMemcpyDeviceToHost, stream_));
    mark("download");
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream_));
    // One host thread copies about 10 GB/s, which for a 1200x800 float image
    // costs more than the whole GPU frame; several threads share the copy.
    const auto copyStart = std::chrono::steady_clock::now();
    Rgba* destination = frame.image.pixels.data();
    parallelFor(std::min(kCopyThreads, resolveThreadCount(0)), static_cast<std::int64_t>(pixels),
                1 << 16, [&](std::int64_t begin, std::int64_t end) {
                  std::copy(hostImage_ + begin, hostImage_ + end, destination + begin);
                });
    const double copyMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - copyStart)
            .count();

    for (std::size_t i = 0; i < stageNames.size(); ++i) {
      float ms = 0.0f;
      PBVR_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[i], events_[i + 1]));
      frame.stats.stageMs.emplace_back(stageNames[i], ms);
    }
    frame.stats.stageMs.emplace_back("host_copy", copyMs);  // pinned buffer -> frame.image
    frame.stats.particlesGenerated = totals[0];
    frame.stats.particlesEmitted = totals[1];
    frame.stats.particlesProjected = totals[2];
    if (plan.density == kOpacityDensity) {
      frame.stats.expectedCandidates = fixedTotal(totals[3], totals[4]);
      frame.stats.densityScale = budgetScale(frame.stats.expectedCandidates, plan.particleBudget);
    } else {
      frame.stats.expectedCandidates = static_cast<double>(plan.particleBudget);
    }
  }

 private:
  int blocksFor(std::int64_t n) const {
    const std::int64_t blocks = (n + kBlock - 1) / kBlock;
    return static_cast<int>(
        std::min<std::int64_t>(std::max<std::int64_t>(blocks, 1), persistentBlocks()));
  }
  int persistentBlocks() const { return properties_.multiProcessorCount * 8; }

  template <typename T>
  void copyToDevice(DeviceBuffer<T>& buffer, const std::vector<T>& values) {
    buffer.reserve(values.size());
    PBVR_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), values.data(), values.size() * sizeof(T),
                                    cudaMemcpyHostToDevice, stream_));
  }

  /// Estimates what the frame will allocate, refuses it with a clear message
  /// when it does not fit, then allocates.
  void reserveAll(const Scene& scene, const FramePlan& plan, bool upload) {
    const auto cells = static_cast<std::size_t>(scene.cellCount());
    const auto points = static_cast<std::size_t>(scene.pointCount());
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    std::size_t scanBytes = 0;
    PBVR_CUDA_CHECK(
        cub::DeviceScan::InclusiveSum(nullptr, scanBytes, static_cast<std::uint64_t*>(nullptr),
                                      static_cast<std::uint64_t*>(nullptr), scene.cellCount()));
    const std::size_t keyBytes = keys_.growthBytes(plan.subpixelCount());
    std::size_t needed = keyBytes + counts_.growthBytes(cells) + offsets_.growthBytes(cells + 1) +
                         scanTemp_.growthBytes(scanBytes) + image_.growthBytes(pixels) +
                         (plan.gaussian ? unfiltered_.growthBytes(pixels) : 0) +
                         (plan.classification == kPre ? vertexColor_.growthBytes(points) : 0) +
                         tf_.growthBytes(plan.tfTable->size()) +
                         (plan.density == kOpacityDensity ? cellBound_.growthBytes(cells) : 0);
    if (upload)
      needed +=
          4 * sizeof(float) * points + 4 * sizeof(std::int32_t) * cells + sizeof(double) * cells;
    if (needed > 0) {
      std::size_t freeBytes = 0, totalBytes = 0;
      PBVR_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &totalBytes));
      if (needed > freeBytes)
        throw OutOfMemoryError("the frame needs " + mib(needed) +
                               " more GPU memory (subpixel buffer " + std::to_string(plan.width) +
                               "x" + std::to_string(plan.height) + " at level " +
                               std::to_string(plan.level) + ": " + mib(plan.subpixelCount() * 8) +
                               "), but only " + mib(freeBytes) + " of " + mib(totalBytes) +
                               " are free; lower the image size or the subpixel level");
    }
    keys_.reserve(plan.subpixelCount());
    counts_.reserve(cells);
    offsets_.reserve(cells + 1);
    scanTemp_.reserve(scanBytes);
    scanBytes_ = scanBytes;
    image_.reserve(pixels);
    if (plan.gaussian) unfiltered_.reserve(pixels);
    if (plan.classification == kPre) vertexColor_.reserve(points);
    counters_.reserve(4);
    if (plan.density == kOpacityDensity) cellBound_.reserve(cells);
    if (pixels > hostPixels_) {
      if (hostImage_ != nullptr) PBVR_CUDA_CHECK(cudaFreeHost(hostImage_));
      hostImage_ = nullptr;
      hostPixels_ = 0;
      if (cudaMallocHost(&hostImage_, pixels * sizeof(Rgba)) != cudaSuccess) {
        cudaGetLastError();
        hostImage_ = nullptr;
        throw OutOfMemoryError("the image needs " + mib(pixels * sizeof(Rgba)) +
                               " of pinned host memory, which could not be allocated");
      }
      hostPixels_ = pixels;
    }
  }

  int device_ = 0;
  cudaDeviceProp properties_{};
  cudaStream_t stream_ = nullptr;
  cudaEvent_t events_[12] = {};
  std::uint64_t uploadedScene_ = 0;
  DeviceBuffer<float> px_, py_, pz_, scalar_;
  DeviceBuffer<std::int32_t> tets_;
  DeviceBuffer<double> volume_, cellBound_;
  DeviceBuffer<Rgba> tf_, vertexColor_, image_, unfiltered_;
  DeviceBuffer<std::uint64_t> counts_, offsets_, keys_;
  DeviceBuffer<unsigned char> scanTemp_;
  std::size_t scanBytes_ = 0;
  DeviceBuffer<unsigned long long> counters_;
  Rgba* hostImage_ = nullptr;
  std::size_t hostPixels_ = 0;
};

}  // namespace

int cudaDeviceCount() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" status
    return 0;
  }
  return count;
}

std::unique_ptr<Backend> makeCudaBackend() {
  if (cudaDeviceCount() <= 0)
    throw BackendUnavailableError("the CUDA backend is not available: no CUDA device was found");
  return std::make_unique<CudaBackend>();
}

}  // namespace pbvr::detail
