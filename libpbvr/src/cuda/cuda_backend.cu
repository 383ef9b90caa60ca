// pbvr: the CUDA backend: the core functions launched as kernels.
//
// Thread mapping for particle generation: each thread takes a run of
// kCandidatesPerThread consecutive candidates of the frame, in a persistent
// grid-stride loop, finds the cell of its first by binary search in the
// prefix sum of the counts of the cells that have candidates (compacted with
// the budget, so that cells the TF leaves empty cost nothing), and walks on
// through the cells its run covers, loading each cell's corners once. One
// thread per cell would leave a warp waiting for its largest cell (real
// meshes have cell volumes, hence counts, spread over orders of magnitude),
// and one thread per candidate loads the corners once per candidate; runs of
// equal length give every thread the same work and load a cell once per run.
// The lanes of a warp step through their runs in lockstep, so only the (rare)
// cell changes and the emitted candidates' projection diverge.
#include <cuda_runtime.h>

#include <thrust/iterator/counting_iterator.h>
#include <cub/device/device_scan.cuh>
#include <cub/device/device_select.cuh>

#include <chrono>
#include <string>
#include <vector>

#include "backend.hpp"
#include "budget_inputs.hpp"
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
// Long enough that the corners are loaded once per run for most runs (cells
// hold about 100 candidates in the benchmarks), short enough that a block's
// step of kBlock runs stays balanced across the grid.
constexpr int kCandidatesPerThread = 16;
// TF tables up to this many entries are staged in shared memory (16 KiB).
constexpr int kSharedTfEntries = 1024;

__global__ void packKernel(const float* px, const float* py, const float* pz, const float* scalar,
                           std::int64_t points, PackedPoint* packed) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    packed[p] = {px[p], py[p], pz[p], scalar[p]};
}

/// First pass: each cell's bound, and the exact fixed-point sum of the cell
/// means (sum[0] = high word, sum[1] = low word).
__global__ void boundKernel(SceneView scene, ParticleFrame frame, const double* volume,
                            double candidatesPerBoundVolume, double* bound,
                            unsigned long long* sum) {
  Sum128 local;
  for (std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       c < scene.cellCount; c += static_cast<std::int64_t>(gridDim.x) * blockDim.x) {
    const double b = volume[c] > 0.0 ? cellBound(scene, c, frame) : 0.0;
    bound[c] = b;
    local.add(fixedMean(cellMean(volume[c], b, candidatesPerBoundVolume)));
  }
  if (local.lo != 0) {
    const unsigned long long before = atomicAdd(&sum[1], local.lo);
    if (before + local.lo < before) atomicAdd(&sum[0], 1ull);
  }
  if (local.hi != 0) atomicAdd(&sum[0], local.hi);
}

/// Second pass: the counts (opacity-correct mode: at the means scaled to the budget).
__global__ void countKernel(int density, const double* volume, const double* bound,
                            double candidatesPerBoundVolume, const unsigned long long* sum,
                            std::uint64_t budget, std::uint64_t seed, std::int64_t cells,
                            std::uint64_t* counts) {
  const double scale =
      density == kOpacityDensity ? budgetScale(fixedTotal(sum[0], sum[1]), budget) : 1.0;
  for (std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x; c < cells;
       c += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    counts[c] = cellCandidateCount(cellMean(volume[c], bound[c], candidatesPerBoundVolume), scale,
                                   seed, static_cast<std::uint64_t>(c));
}

__global__ void classifyKernel(TfView tf, const float* scalar, std::int64_t points, Rgba* color) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    color[p] = classifyVertex(tf, scalar[p]);
}

/// offsets[k] = first candidate of the k-th cell with candidates; offsets[n] =
/// total. Returns the largest k in [lo, hi] with offsets[k] <= candidate: the
/// cell that holds it.
__device__ std::int64_t findCell(const std::uint64_t* offsets, std::int64_t lo, std::int64_t hi,
                                 std::uint64_t candidate) {
  while (lo < hi) {
    const std::int64_t mid = (lo + hi + 1) / 2;
    if (offsets[mid] <= candidate)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

/// Cells with candidates ("live" cells), for cub::DeviceSelect: generation
/// walks only these.
struct HasCandidates {
  const std::uint64_t* counts;
  __device__ bool operator()(std::int64_t cell) const { return counts[cell] > 0; }
};

/// liveOffsets[k] = first candidate of the k-th cell with candidates, and
/// liveOffsets[n] = the total (offsets has one entry per cell + 1).
__global__ void liveOffsetsKernel(const std::int64_t* liveCells, const std::int64_t* liveCount,
                                  const std::uint64_t* offsets, std::int64_t cells,
                                  std::uint64_t* liveOffsets) {
  const std::int64_t n = *liveCount;
  for (std::int64_t k = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x; k <= n;
       k += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    liveOffsets[k] = k < n ? offsets[liveCells[k]] : offsets[cells];
}

__device__ void addWarpSum(unsigned long long value, unsigned long long* target) {
  for (int offset = 16; offset > 0; offset /= 2)
    value += __shfl_down_sync(0xffffffffu, value, offset);
  if ((threadIdx.x & 31) == 0 && value != 0) atomicAdd(target, value);
}

/// counters[0] = emitted, counters[1] = projected, counters[2] = culled.
/// One instance per mode, as on the CPU: the mode branches fold away.
template <int Classification, int Density>
__global__ void __launch_bounds__(kBlock)
    generateKernel(SceneView scene, ParticleFrame frame, const std::int64_t* liveCells,
                   const std::uint64_t* offsets, const std::int64_t* liveCount, std::uint64_t* keys,
                   unsigned long long* counters) {
  frame.classification = Classification;
  frame.density = Density;
  // The TF is read by every candidate: from shared memory, not through L1.
  __shared__ Rgba sharedTf[kSharedTfEntries];
  if (frame.tf.size <= kSharedTfEntries) {
    for (int i = threadIdx.x; i < frame.tf.size; i += blockDim.x) sharedTf[i] = frame.tf.table[i];
    frame.tf.table = sharedTf;
  }
  const std::int64_t lives = *liveCount;  // cells with candidates
  const std::uint64_t total = offsets[lives];
  const std::uint64_t span = static_cast<std::uint64_t>(blockDim.x) * kCandidatesPerThread;
  unsigned long long emitted = 0, projected = 0, culled = 0;
  // A block's step covers few cells: two threads find the cells of its first
  // and last candidate, and every thread then searches only between them.
  __shared__ std::int64_t blockCells[2];
  for (std::uint64_t base = blockIdx.x * span; base < total; base += gridDim.x * span) {
    if (threadIdx.x < 2) {
      const std::uint64_t last = (base + span < total ? base + span : total) - 1;
      blockCells[threadIdx.x] = findCell(offsets, 0, lives - 1, threadIdx.x == 0 ? base : last);
    }
    __syncthreads();  // also orders the shared TF before its first use
    std::uint64_t g = base + threadIdx.x * static_cast<std::uint64_t>(kCandidatesPerThread);
    const std::uint64_t end = g + kCandidatesPerThread < total ? g + kCandidatesPerThread : total;
    if (g < end) {
      std::int64_t live = findCell(offsets, blockCells[0], blockCells[1], g);
      std::int64_t cell = liveCells[live];
      std::uint64_t cellStart = offsets[live], cellEnd = offsets[live + 1];
      CellData data = loadCell(scene, cell, Classification);
      bool skip = cellCulled(data, frame);
      while (g < end) {
        if (g >= cellEnd) {  // on to the next cell with candidates
          ++live;
          cell = liveCells[live];
          cellStart = cellEnd;
          cellEnd = offsets[live + 1];
          data = loadCell(scene, cell, Classification);
          skip = cellCulled(data, frame);
        }
        if (skip) {
          const std::uint64_t stop = cellEnd < end ? cellEnd : end;
          culled += stop - g;
          g = stop;
          continue;
        }
        const ParticleResult p =
            sampleParticle(data, frame, static_cast<std::uint64_t>(cell), g - cellStart);
        emitted += p.emitted;
        if (p.inView) {
          ++projected;
          atomicMin(reinterpret_cast<unsigned long long*>(keys + p.subpixel),
                    static_cast<unsigned long long>(p.key));
        }
        ++g;
      }
    }
    __syncthreads();  // blockCells is rewritten in the next step
  }
  addWarpSum(emitted, &counters[0]);
  addWarpSum(projected, &counters[1]);
  addWarpSum(culled, &counters[2]);
}

using GenerateKernel = void (*)(SceneView, ParticleFrame, const std::int64_t*, const std::uint64_t*,
                                const std::int64_t*, std::uint64_t*, unsigned long long*);
constexpr GenerateKernel kGenerateKernels[3][2] = {
    {generateKernel<kPost, kPaperDensity>, generateKernel<kPost, kOpacityDensity>},
    {generateKernel<kPre, kPaperDensity>, generateKernel<kPre, kOpacityDensity>},
    {generateKernel<kPixel, kPaperDensity>, generateKernel<kPixel, kOpacityDensity>}};

/// Also empties the pixel's subpixels for the next frame: the keys are read
/// here anyway, and writing them back costs less than a separate clear pass.
__global__ void superimposeKernel(std::uint64_t* keys, SuperimposeView view, Rgba* image) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x;
  const int y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= view.width || y >= view.height) return;
  image[static_cast<std::uint64_t>(y) * view.width + x] = superimposePixel(keys, view, x, y);
  const int l = view.level;
  const std::uint64_t rowLength = static_cast<std::uint64_t>(view.width) * l;
  for (int sy = 0; sy < l; ++sy) {
    std::uint64_t* row = keys + (static_cast<std::uint64_t>(y) * l + sy) * rowLength +
                         static_cast<std::uint64_t>(x) * l;
    for (int sx = 0; sx < l; ++sx) row[sx] = kEmptyKey;
  }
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
    if (const cudaError_t status = cudaFuncGetAttributes(&attributes, kGenerateKernels[0][0]);
        status != cudaSuccess) {
      cudaGetLastError();
      throw BackendUnavailableError(std::string("the CUDA backend has no code for this GPU (") +
                                    properties_.name + ", compute capability " +
                                    std::to_string(properties_.major) + "." +
                                    std::to_string(properties_.minor) +
                                    "); rebuild with CMAKE_CUDA_ARCHITECTURES including it (" +
                                    cudaGetErrorString(status) + ")");
    }
    // A persistent grid for generation: as many blocks as are resident at once.
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 2; ++d) {
        int perSm = 0;
        PBVR_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
            &perSm, kGenerateKernels[c][d], kBlock, 0));
        generateBlocks_[c][d] = std::max(perSm, 1) * properties_.multiProcessorCount;
      }
    // The solver that shares the GPU keeps priority: render on the lowest.
    int leastPriority = 0, greatestPriority = 0;
    PBVR_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&leastPriority, &greatestPriority));
    PBVR_CUDA_CHECK(cudaStreamCreateWithPriority(&stream_, cudaStreamNonBlocking, leastPriority));
    for (cudaEvent_t& event : events_) PBVR_CUDA_CHECK(cudaEventCreate(&event));
    PBVR_CUDA_CHECK(cudaMallocHost(&hostTotals_, kTotals * sizeof(std::uint64_t)));
  }
  ~CudaBackend() override {
    for (cudaEvent_t event : events_) cudaEventDestroy(event);
    if (hostImage_ != nullptr) cudaFreeHost(hostImage_);
    if (hostTotals_ != nullptr) cudaFreeHost(hostTotals_);
    cudaStreamDestroy(stream_);
  }

  BackendKind kind() const override { return BackendKind::Cuda; }

  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    frame.stats.device = properties_.name;
    const std::int64_t cells = scene.cellCount();
    const std::int64_t points = scene.pointCount();
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    const bool upload = scene.id() != uploadedScene_;
    const bool toHost = plan.imageOnHost;
    reserveAll(scene, plan, upload);

    std::vector<const char*> stageNames;
    int eventIndex = 0;
    auto mark = [&](const char* stage) {
      if (stage != nullptr) stageNames.push_back(stage);
      PBVR_CUDA_CHECK(cudaEventRecord(events_[eventIndex++], stream_));
    };
    mark(nullptr);

    if (upload) {
      cache_.invalidate();
      uploadedScene_ = 0;
      copyToDevice(px_, scene.px());
      copyToDevice(py_, scene.py());
      copyToDevice(pz_, scene.pz());
      copyToDevice(scalar_, scene.scalar());
      copyToDevice(tets_, scene.tets());
      copyToDevice(volume_, scene.cellVolume());
      packKernel<<<blocksFor(points), kBlock, 0, stream_>>>(px_.data(), py_.data(), pz_.data(),
                                                            scalar_.data(), points, packed_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      uploadedScene_ = scene.id();
      mark("upload");
    }
    // A pageable copy costs about 10 us; a TF that stays (camera moves,
    // progressive frames) is not copied again.
    if (*plan.tfTable != uploadedTf_) {
      uploadedTf_.clear();
      copyToDevice(tf_, *plan.tfTable);
      uploadedTf_ = *plan.tfTable;
    }
    const TfView tf = plan.tfView(tf_.data());
    const int gridCells = blocksFor(cells);

    if (plan.classification == kPre) {
      classifyKernel<<<blocksFor(points), kBlock, 0, stream_>>>(tf, scalar_.data(), points,
                                                                vertexColor_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      mark("classify");
    }

    const SceneView view{px_.data(),        py_.data(),     pz_.data(),
                         tets_.data(),      scalar_.data(), vertexColor_.data(),
                         cellBound_.data(), cells,          packed_.data()};
    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    // Bounds, counts and prefix sum: each kept while its inputs stay
    // (budget_inputs.hpp); a camera move in paper mode reuses all three.
    const BoundInputs inputs = BoundInputs::of(scene, plan);
    const bool boundsHeld = cache_.boundsValid(inputs);
    const bool countsHeld = cache_.countsValid(inputs, plan.seed, plan.particleBudget);
    if (!boundsHeld) {
      cache_.invalidate();
      PBVR_CUDA_CHECK(
          cudaMemsetAsync(totals_.data() + kBoundSum, 0, 2 * sizeof(unsigned long long), stream_));
      boundKernel<<<gridCells, kBlock, 0, stream_>>>(view, particleFrame, volume_.data(),
                                                     plan.candidatesPerBoundVolume,
                                                     cellBound_.data(), totals_.data() + kBoundSum);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    if (!countsHeld) {
      cache_.invalidateCounts();
      countKernel<<<gridCells, kBlock, 0, stream_>>>(
          plan.density, volume_.data(), cellBound_.data(), plan.candidatesPerBoundVolume,
          totals_.data() + kBoundSum, plan.particleBudget, plan.seed, cells, counts_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    mark("budget");  // kept stages still report (0 ms), so every frame lists the same stages
    if (!countsHeld) {
      PBVR_CUDA_CHECK(cudaMemsetAsync(offsets_.data(), 0, sizeof(std::uint64_t), stream_));
      std::size_t scanBytes = scanBytes_;
      PBVR_CUDA_CHECK(cub::DeviceScan::InclusiveSum(scanTemp_.data(), scanBytes, counts_.data(),
                                                    offsets_.data() + 1, cells, stream_));
      std::size_t selectBytes = scanBytes_;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          scanTemp_.data(), selectBytes, thrust::counting_iterator<std::int64_t>(0),
          liveCells_.data(), liveCount_.data(), cells, HasCandidates{counts_.data()}, stream_));
      liveOffsetsKernel<<<gridCells, kBlock, 0, stream_>>>(
          liveCells_.data(), liveCount_.data(), offsets_.data(), cells, liveOffsets_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    mark("scan");

    PBVR_CUDA_CHECK(
        cudaMemsetAsync(totals_.data() + kEmitted, 0, 3 * sizeof(unsigned long long), stream_));
    // The previous frame's superimpose left its subpixels empty; clear only
    // what it did not cover (a new or larger buffer, or a frame that failed).
    if (emptyKeys_ < plan.subpixelCount())
      PBVR_CUDA_CHECK(cudaMemsetAsync(keys_.data(), 0xff,
                                      plan.subpixelCount() * sizeof(std::uint64_t),
                                      stream_));  // all bits set = kEmptyKey
    emptyKeys_ = 0;
    mark("clear");

    kGenerateKernels
        [plan.classification]
        [plan.density]<<<generateBlocks_[plan.classification][plan.density], kBlock, 0, stream_>>>(
            view, particleFrame, liveCells_.data(), liveOffsets_.data(), liveCount_.data(),
            keys_.data(), totals_.data() + kEmitted);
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

    if (toHost)
      PBVR_CUDA_CHECK(cudaMemcpyAsync(hostImage_, image_.data(), pixels * sizeof(Rgba),
                                      cudaMemcpyDeviceToHost, stream_));
    // The frame's totals in one copy to pinned memory: three pageable
    // copies cost about 30 us, more than a sparse frame's generation.
    PBVR_CUDA_CHECK(cudaMemcpyAsync(totals_.data() + kGenerated, offsets_.data() + cells,
                                    sizeof(std::uint64_t), cudaMemcpyDeviceToDevice, stream_));
    PBVR_CUDA_CHECK(cudaMemcpyAsync(hostTotals_, totals_.data(), kTotals * sizeof(std::uint64_t),
                                    cudaMemcpyDeviceToHost, stream_));
    mark("download");
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream_));
    emptyKeys_ = plan.subpixelCount();
    if (!boundsHeld) cache_.boundsMade(inputs);
    if (!countsHeld) cache_.countsMade(plan.seed, plan.particleBudget);

    if (toHost) {
      // One host thread copies about 10 GB/s, which for a 1200x800 float image
      // costs more than the whole GPU frame; several threads share the copy.
      const auto copyStart = std::chrono::steady_clock::now();
      Rgba* destination = frame.image.pixels.data();
      parallelFor(std::min(kCopyThreads, resolveThreadCount(0)), static_cast<std::int64_t>(pixels),
                  1 << 16, [&](std::int64_t begin, std::int64_t end) {
                    std::copy(hostImage_ + begin, hostImage_ + end, destination + begin);
                  });
      hostCopyMs_ =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - copyStart)
              .count();
    } else {
      frame.devicePixels = image_.data();
    }

    for (std::size_t i = 0; i < stageNames.size(); ++i) {
      float ms = 0.0f;
      PBVR_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[i], events_[i + 1]));
      frame.stats.stageMs.emplace_back(stageNames[i], ms);
    }
    if (toHost) frame.stats.stageMs.emplace_back("host_copy", hostCopyMs_);  // pinned -> image
    frame.stats.budgetReused = countsHeld;
    frame.stats.particlesGenerated = hostTotals_[kGenerated];
    frame.stats.particlesEmitted = hostTotals_[kEmitted];
    frame.stats.particlesProjected = hostTotals_[kEmitted + 1];
    frame.stats.particlesCulled = hostTotals_[kEmitted + 2];
    frame.stats.expectedCandidates = fixedTotal(hostTotals_[kBoundSum], hostTotals_[kBoundSum + 1]);
    frame.stats.densityScale =
        plan.density == kOpacityDensity
            ? budgetScale(frame.stats.expectedCandidates, plan.particleBudget)
            : 1.0;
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
    std::size_t scanBytes = 0, selectBytes = 0;
    PBVR_CUDA_CHECK(
        cub::DeviceScan::InclusiveSum(nullptr, scanBytes, static_cast<std::uint64_t*>(nullptr),
                                      static_cast<std::uint64_t*>(nullptr), scene.cellCount()));
    PBVR_CUDA_CHECK(cub::DeviceSelect::If(
        nullptr, selectBytes, thrust::counting_iterator<std::int64_t>(0),
        static_cast<std::int64_t*>(nullptr), static_cast<std::int64_t*>(nullptr), scene.cellCount(),
        HasCandidates{nullptr}));
    scanBytes = std::max(scanBytes, selectBytes);  // one temporary serves both
    const std::size_t keyBytes = keys_.growthBytes(plan.subpixelCount());
    std::size_t needed = keyBytes + counts_.growthBytes(cells) + offsets_.growthBytes(cells + 1) +
                         liveCells_.growthBytes(cells) + liveOffsets_.growthBytes(cells + 1) +
                         scanTemp_.growthBytes(scanBytes) + image_.growthBytes(pixels) +
                         (plan.gaussian ? unfiltered_.growthBytes(pixels) : 0) +
                         (plan.classification == kPre ? vertexColor_.growthBytes(points) : 0) +
                         tf_.growthBytes(plan.tfTable->size()) + cellBound_.growthBytes(cells);
    if (upload)
      needed += 4 * sizeof(float) * points + packed_.growthBytes(points) +
                4 * sizeof(std::int32_t) * cells + sizeof(double) * cells;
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
    if (keys_.growthBytes(plan.subpixelCount()) > 0) emptyKeys_ = 0;
    keys_.reserve(plan.subpixelCount());
    counts_.reserve(cells);
    offsets_.reserve(cells + 1);
    liveCells_.reserve(cells);
    liveOffsets_.reserve(cells + 1);
    liveCount_.reserve(1);
    scanTemp_.reserve(scanBytes);
    scanBytes_ = scanBytes;
    image_.reserve(pixels);
    if (plan.gaussian) unfiltered_.reserve(pixels);
    if (plan.classification == kPre) vertexColor_.reserve(points);
    totals_.reserve(kTotals);
    cellBound_.reserve(cells);
    if (upload) packed_.reserve(points);
    if (plan.imageOnHost && pixels > hostPixels_) {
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
  // Leading keys known to be kEmptyKey: superimpose empties what it reads.
  std::size_t emptyKeys_ = 0;
  // The cells with candidates, their first candidates (+ the total) and count.
  DeviceBuffer<std::int64_t> liveCells_, liveCount_;
  DeviceBuffer<std::uint64_t> liveOffsets_;
  DeviceBuffer<unsigned char> scanTemp_;
  std::size_t scanBytes_ = 0;
  // The frame's totals: generated, then emitted, projected and culled (the
  // generate kernel's counters), then the bound sum (high, low words), which
  // stays while the bounds do.
  static constexpr int kGenerated = 0, kEmitted = 1, kBoundSum = 4, kTotals = 6;
  DeviceBuffer<unsigned long long> totals_;
  std::uint64_t* hostTotals_ = nullptr;  // pinned
  std::vector<Rgba> uploadedTf_;         // what tf_ holds
  DeviceBuffer<PackedPoint> packed_;
  BudgetCache cache_;
  int generateBlocks_[3][2] = {};  // per mode: as many as are resident at once
  double hostCopyMs_ = 0.0;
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

void copyFromDevice(const Rgba* device, std::size_t count, Rgba* host) {
  PBVR_CUDA_CHECK(cudaMemcpy(host, device, count * sizeof(Rgba), cudaMemcpyDeviceToHost));
}

std::unique_ptr<Backend> makeCudaBackend() {
  if (cudaDeviceCount() <= 0)
    throw BackendUnavailableError("the CUDA backend is not available: no CUDA device was found");
  return std::make_unique<CudaBackend>();
}

}  // namespace pbvr::detail
