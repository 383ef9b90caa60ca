// pbvr: the CUDA backend: the core functions launched as kernels.
//
// Thread mapping for particle generation: each thread takes a run of
// kCandidatesPerThread consecutive candidates of the frame, in a persistent
// grid-stride loop, finds the cell of its first by binary search in the
// prefix sum of the counts of the cells that drew candidates (listed as the
// counts are drawn, from the "live" cells, those whose mean is above zero,
// which are compacted when the means are made: cells the TF leaves empty cost
// nothing, not even in the budgets of the next seeds), and walks on
// through the cells its run covers, loading each cell's corners once. One
// thread per cell would leave a warp waiting for its largest cell (real
// meshes have cell volumes, hence counts, spread over orders of magnitude),
// and one thread per candidate loads the corners once per candidate; runs of
// equal length give every thread the same work and load a cell once per run.
// The lanes of a warp step through their runs in lockstep, so only the (rare)
// cell changes and the emitted candidates' projection diverge.
#include <cuda_runtime.h>

#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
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
// Generation: blocks of 128 with at most 102 registers a thread, so that 5
// are resident per SM (20 warps). The kernel is bound by the latency of its
// loads and atomics; 256-thread blocks at 96 registers fit only 2 (16
// warps), and capping at 80 or 64 registers spills (H200, bench_render:
// generate 0.445 ms on Dragon with 256 x 2, 0.399 with 128 x 5).
constexpr int kGenerateBlock = 128, kGenerateBlocksPerSm = 5;
constexpr int kCopyThreads = 4;
// Long enough that the corners are loaded once per run for most runs (cells
// hold about 100 candidates in the benchmarks), short enough that a block's
// step of kGenerateBlock runs stays balanced across the grid.
constexpr int kCandidatesPerThread = 16;
// TF tables up to this many entries are staged in shared memory (16 KiB).
constexpr int kSharedTfEntries = 1024;
// Screen tiles of 32 x 32 subpixels record whether a particle landed in
// them this frame, so that superimpose reads (and empties) only those.
constexpr int kTileShift = 5;

// The frame's totals on the device, copied to the host in one piece:
// generated, emitted, projected and culled; the number of cells that drew
// candidates, which stays while the counts do; the bound sum (high, low
// words), which stays while the bounds do; the number of live cells, which
// stays while the means do.
constexpr int kGenerated = 0, kEmitted = 1, kProjected = 2, kCulled = 3, kDrawnCount = 4,
              kBoundSum = 5, kLiveCount = 7, kTotals = 8;

/// Which screen tiles hold a particle: those whose stamp is this frame's.
/// Stamps, not flags, so that no pass has to clear them.
struct TileMarks {
  std::uint32_t* stamps;
  std::uint32_t stamp;
  int tilesX;
};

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

/// Cells with candidates in expectation ("live" cells), for cub::DeviceSelect:
/// counts are drawn, and generation walks, only for these.
struct HasMean {
  const double* volume;
  const double* bound;
  double candidatesPerBoundVolume;
  __device__ bool operator()(std::int64_t cell) const {
    return cellMean(volume[cell], bound[cell], candidatesPerBoundVolume) > 0.0;
  }
};

/// The live cells' means (opacity-correct mode: scaled to the budget), with
/// what their Poisson draws need that does not depend on the seed.
__global__ void liveMeansKernel(int density, const std::int64_t* liveCells,
                                const unsigned long long* liveCount, const double* volume,
                                const double* bound, double candidatesPerBoundVolume,
                                const unsigned long long* sum, std::uint64_t budget,
                                PoissonMean* means) {
  const double scale =
      density == kOpacityDensity ? budgetScale(fixedTotal(sum[0], sum[1]), budget) : 1.0;
  const auto lives = static_cast<std::int64_t>(*liveCount);
  for (std::int64_t k = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x; k < lives;
       k += static_cast<std::int64_t>(gridDim.x) * blockDim.x) {
    const std::int64_t c = liveCells[k];
    means[k] = cellPoissonMean(cellMean(volume[c], bound[c], candidatesPerBoundVolume), scale);
  }
}

/// The seed's counts of the live cells. The cells that drew candidates are
/// appended to drawnCells and drawnCounts (*drawnCount of them, zero before),
/// a warp's at a time, so that generation meets no empty cell (small cells
/// draw none for most seeds). The list's order is the warps' and does not
/// matter: a candidate depends only on (seed, cell, index), and the nearest
/// particle wins a subpixel in any order of the atomics.
__global__ void drawCountsKernel(const PoissonMean* means, const std::int64_t* liveCells,
                                 const unsigned long long* liveCount, std::uint64_t seed,
                                 std::int64_t* drawnCells, std::uint64_t* drawnCounts,
                                 unsigned long long* drawnCount) {
  const auto lives = static_cast<std::int64_t>(*liveCount);
  const int lane = threadIdx.x & 31;
  // Every lane takes every step, as the ballot needs (blockDim.x is a
  // multiple of 32).
  for (std::int64_t step = blockIdx.x * static_cast<std::int64_t>(blockDim.x); step < lives;
       step += static_cast<std::int64_t>(gridDim.x) * blockDim.x) {
    const std::int64_t k = step + threadIdx.x;
    std::int64_t cell = 0;
    std::uint64_t count = 0;
    if (k < lives) {
      cell = liveCells[k];
      count = poissonCount(means[k], seed, static_cast<std::uint64_t>(cell));
    }
    const unsigned drew = __ballot_sync(0xffffffffu, count > 0);
    if (drew == 0) continue;
    const int leader = __ffs(drew) - 1;
    unsigned long long first = 0;
    if (lane == leader)
      first = atomicAdd(drawnCount, static_cast<unsigned long long>(__popc(drew)));
    first = __shfl_sync(0xffffffffu, first, leader);
    if (count > 0) {
      const unsigned long long at = first + __popc(drew & ((1u << lane) - 1u));
      drawnCells[at] = cell;
      drawnCounts[at] = count;
    }
  }
}

/// The scan's input: the drawn cells' counts, then zeros up to the items the
/// host asks for (it does not know how many cells drew).
struct DrawnCountAt {
  const std::uint64_t* drawnCounts;
  const unsigned long long* drawnCount;
  __device__ std::uint64_t operator()(std::int64_t k) const {
    return static_cast<unsigned long long>(k) < *drawnCount ? drawnCounts[k] : 0;
  }
};
using DrawnCountIterator =
    thrust::transform_iterator<DrawnCountAt, thrust::counting_iterator<std::int64_t>,
                               std::uint64_t>;

__global__ void classifyKernel(TfView tf, const float* scalar, std::int64_t points, Rgba* color) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    color[p] = classifyVertex(tf, scalar[p]);
}

/// offsets[k] = first candidate of the k-th cell that drew candidates;
/// offsets[n] = total. Returns the largest k in [lo, hi] with offsets[k] <=
/// candidate: the cell that holds it.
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

__device__ void addWarpSum(unsigned long long value, unsigned long long* target) {
  for (int offset = 16; offset > 0; offset /= 2)
    value += __shfl_down_sync(0xffffffffu, value, offset);
  if ((threadIdx.x & 31) == 0 && value != 0) atomicAdd(target, value);
}

/// Adds to totals[kEmitted], [kProjected] and [kCulled]; sets [kGenerated].
/// One instance per mode, as on the CPU: the mode branches fold away.
template <int Classification, int Density>
__global__ void __launch_bounds__(kGenerateBlock, kGenerateBlocksPerSm)
    generateKernel(SceneView scene, ParticleFrame frame, const std::int64_t* drawnCells,
                   const std::uint64_t* offsets, std::uint64_t* keys, TileMarks marks,
                   unsigned long long* totals) {
  frame.classification = Classification;
  frame.density = Density;
  const auto drawn = static_cast<std::int64_t>(totals[kDrawnCount]);
  const std::uint64_t total = offsets[drawn];
  const std::uint64_t span = static_cast<std::uint64_t>(blockDim.x) * kCandidatesPerThread;
  if (blockIdx.x == 0 && threadIdx.x == 0) totals[kGenerated] = total;
  // A sparse frame leaves most of the persistent grid without candidates:
  // those blocks leave before staging the TF.
  if (blockIdx.x * span >= total) return;
  // The TF is read by every candidate: from shared memory, not through L1.
  __shared__ Rgba sharedTf[kSharedTfEntries];
  if (frame.tf.size <= kSharedTfEntries) {
    for (int i = threadIdx.x; i < frame.tf.size; i += blockDim.x) sharedTf[i] = frame.tf.table[i];
    frame.tf.table = sharedTf;
  }
  unsigned long long emitted = 0, projected = 0, culled = 0;
  // A block's step covers few cells: two threads find the cells of its first
  // and last candidate, and every thread then searches only between them.
  __shared__ std::int64_t blockCells[2];
  for (std::uint64_t base = blockIdx.x * span; base < total; base += gridDim.x * span) {
    if (threadIdx.x < 2) {
      const std::uint64_t last = (base + span < total ? base + span : total) - 1;
      blockCells[threadIdx.x] = findCell(offsets, 0, drawn - 1, threadIdx.x == 0 ? base : last);
    }
    __syncthreads();  // also orders the shared TF before its first use
    std::uint64_t g = base + threadIdx.x * static_cast<std::uint64_t>(kCandidatesPerThread);
    const std::uint64_t end = g + kCandidatesPerThread < total ? g + kCandidatesPerThread : total;
    if (g < end) {
      std::int64_t listed = findCell(offsets, blockCells[0], blockCells[1], g);
      std::int64_t cell = drawnCells[listed];
      std::uint64_t cellStart = offsets[listed], cellEnd = offsets[listed + 1];
      CellData data = loadCell(scene, cell, Classification);
      bool skip = cellCulled(data, frame);
      while (g < end) {
        if (g >= cellEnd) {  // on to the next cell
          ++listed;
          cell = drawnCells[listed];
          cellStart = cellEnd;
          cellEnd = offsets[listed + 1];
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
          // Read first: the tile's line stays in L1, and only its first
          // particle of the frame stores.
          std::uint32_t& tileStamp =
              marks.stamps[(p.row >> kTileShift) * marks.tilesX + (p.column >> kTileShift)];
          if (tileStamp != marks.stamp) tileStamp = marks.stamp;
        }
        ++g;
      }
    }
    __syncthreads();  // blockCells is rewritten in the next step
  }
  addWarpSum(emitted, &totals[kEmitted]);
  addWarpSum(projected, &totals[kProjected]);
  addWarpSum(culled, &totals[kCulled]);
}

using GenerateKernel = void (*)(SceneView, ParticleFrame, const std::int64_t*, const std::uint64_t*,
                                std::uint64_t*, TileMarks, unsigned long long*);
constexpr GenerateKernel kGenerateKernels[3][2] = {
    {generateKernel<kPost, kPaperDensity>, generateKernel<kPost, kOpacityDensity>},
    {generateKernel<kPre, kPaperDensity>, generateKernel<kPre, kOpacityDensity>},
    {generateKernel<kPixel, kPaperDensity>, generateKernel<kPixel, kOpacityDensity>}};
/// Reads only the subpixels of tiles a particle landed in, and empties those
/// that hold one for the next frame: the keys are read here anyway, and
/// writing them back costs less than a separate clear pass.
__global__ void superimposeKernel(std::uint64_t* keys, SuperimposeView view, TileMarks marks,
                                  Rgba* image) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x;
  const int y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= view.width || y >= view.height) return;
  const int l = view.level;
  bool marked = false;
  for (int ty = (y * l) >> kTileShift; ty <= (y * l + l - 1) >> kTileShift; ++ty)
    for (int tx = (x * l) >> kTileShift; tx <= (x * l + l - 1) >> kTileShift; ++tx)
      marked |= marks.stamps[ty * marks.tilesX + tx] == marks.stamp;
  Rgba* pixel = image + static_cast<std::uint64_t>(y) * view.width + x;
  if (!marked) {
    *pixel = emptyPixel(view);
    return;
  }
  *pixel = superimposePixel(keys, view, x, y);
  const std::uint64_t rowLength = static_cast<std::uint64_t>(view.width) * l;
  for (int sy = 0; sy < l; ++sy) {
    std::uint64_t* row = keys + (static_cast<std::uint64_t>(y) * l + sy) * rowLength +
                         static_cast<std::uint64_t>(x) * l;
    for (int sx = 0; sx < l; ++sx)
      if (row[sx] != kEmptyKey) row[sx] = kEmptyKey;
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
            &perSm, kGenerateKernels[c][d], kGenerateBlock, 0));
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
    // Bounds, live cells with their means, counts and prefix sum: each kept
    // while its inputs stay (budget_inputs.hpp); a camera move in paper mode
    // reuses all of them, a new seed only the first two.
    const BoundInputs inputs = BoundInputs::of(scene, plan);
    const bool boundsHeld = cache_.boundsValid(inputs);
    const bool meansHeld = cache_.meansValid(inputs, plan.particleBudget);
    const bool countsHeld = meansHeld && cache_.countsValid(inputs, plan.seed, plan.particleBudget);
    if (!boundsHeld) {
      cache_.invalidate();
      PBVR_CUDA_CHECK(
          cudaMemsetAsync(totals_.data() + kBoundSum, 0, 2 * sizeof(unsigned long long), stream_));
      boundKernel<<<gridCells, kBlock, 0, stream_>>>(view, particleFrame, volume_.data(),
                                                     plan.candidatesPerBoundVolume,
                                                     cellBound_.data(), totals_.data() + kBoundSum);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    if (!meansHeld) {
      cache_.invalidateMeans();
      std::size_t selectBytes = scanBytes_;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          scanTemp_.data(), selectBytes, thrust::counting_iterator<std::int64_t>(0),
          liveCells_.data(), totals_.data() + kLiveCount, cells,
          HasMean{volume_.data(), cellBound_.data(), plan.candidatesPerBoundVolume}, stream_));
      liveMeansKernel<<<gridCells, kBlock, 0, stream_>>>(
          plan.density, liveCells_.data(), totals_.data() + kLiveCount, volume_.data(),
          cellBound_.data(), plan.candidatesPerBoundVolume, totals_.data() + kBoundSum,
          plan.particleBudget, liveMeans_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      PBVR_CUDA_CHECK(cudaMemsetAsync(drawnOffsets_.data(), 0, sizeof(std::uint64_t), stream_));
    }
    // The generate kernel's counters start at zero, and so does the list of
    // cells that drew when the counts are drawn anew.
    PBVR_CUDA_CHECK(cudaMemsetAsync(totals_.data() + kEmitted, 0,
                                    (countsHeld ? 3 : 4) * sizeof(unsigned long long), stream_));
    // Until the frame that compacts them ends, the host does not know how
    // many cells are live (nor, ever, how many drew): that frame scans as
    // many counts as there are cells.
    const std::int64_t scanItems = meansHeld ? hostLiveCount_ : cells;
    if (!countsHeld) {
      cache_.invalidateCounts();
      drawCountsKernel<<<blocksFor(scanItems), kBlock, 0, stream_>>>(
          liveMeans_.data(), liveCells_.data(), totals_.data() + kLiveCount, plan.seed,
          drawnCells_.data(), drawnCounts_.data(), totals_.data() + kDrawnCount);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    mark("budget");  // kept stages still report (0 ms), so every frame lists the same stages
    if (!countsHeld) {
      std::size_t scanBytes = scanBytes_;
      PBVR_CUDA_CHECK(cub::DeviceScan::InclusiveSum(
          scanTemp_.data(), scanBytes,
          DrawnCountIterator(thrust::counting_iterator<std::int64_t>(0),
                             DrawnCountAt{drawnCounts_.data(), totals_.data() + kDrawnCount}),
          drawnOffsets_.data() + 1, scanItems, stream_));
    }
    mark("scan");

    // The previous frame's superimpose left its subpixels empty; clear only
    // what it did not cover (a new or larger buffer, or a frame that failed).
    if (emptyKeys_ < plan.subpixelCount())
      PBVR_CUDA_CHECK(cudaMemsetAsync(keys_.data(), 0xff,
                                      plan.subpixelCount() * sizeof(std::uint64_t),
                                      stream_));  // all bits set = kEmptyKey
    emptyKeys_ = 0;
    if (++tileStamp_ == 0) {  // wrapped around: no stamp may be mistaken for this frame's
      PBVR_CUDA_CHECK(cudaMemsetAsync(tileStamps_.data(), 0,
                                      tileStamps_.capacity() * sizeof(std::uint32_t), stream_));
      tileStamp_ = 1;
    }
    const TileMarks marks{tileStamps_.data(), tileStamp_, tilesX(plan)};
    mark("clear");

    kGenerateKernels[plan.classification][plan.density]<<<
        generateBlocks_[plan.classification][plan.density], kGenerateBlock, 0, stream_>>>(
        view, particleFrame, drawnCells_.data(), drawnOffsets_.data(), keys_.data(), marks,
        totals_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("generate");

    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    const dim3 block2d(16, 16);
    const dim3 grid2d((plan.width + 15) / 16, (plan.height + 15) / 16);
    superimposeKernel<<<grid2d, block2d, 0, stream_>>>(
        keys_.data(), superimpose, marks, plan.gaussian ? unfiltered_.data() : image_.data());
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
    PBVR_CUDA_CHECK(cudaMemcpyAsync(hostTotals_, totals_.data(), kTotals * sizeof(std::uint64_t),
                                    cudaMemcpyDeviceToHost, stream_));
    mark("download");
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream_));
    emptyKeys_ = plan.subpixelCount();
    if (!boundsHeld) cache_.boundsMade(inputs);
    if (!meansHeld) {
      cache_.meansMade(plan.particleBudget);
      hostLiveCount_ = static_cast<std::int64_t>(hostTotals_[kLiveCount]);
    }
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
    frame.stats.particlesProjected = hostTotals_[kProjected];
    frame.stats.particlesCulled = hostTotals_[kCulled];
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
  static int tilesX(const FramePlan& plan) {
    return ((plan.width * plan.level - 1) >> kTileShift) + 1;
  }
  static std::size_t tileCount(const FramePlan& plan) {
    return static_cast<std::size_t>(tilesX(plan)) *
           static_cast<std::size_t>(((plan.height * plan.level - 1) >> kTileShift) + 1);
  }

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
        cub::DeviceScan::InclusiveSum(nullptr, scanBytes,
                                      DrawnCountIterator(thrust::counting_iterator<std::int64_t>(0),
                                                         DrawnCountAt{nullptr, nullptr}),
                                      static_cast<std::uint64_t*>(nullptr), scene.cellCount()));
    PBVR_CUDA_CHECK(cub::DeviceSelect::If(
        nullptr, selectBytes, thrust::counting_iterator<std::int64_t>(0),
        static_cast<std::int64_t*>(nullptr), static_cast<unsigned long long*>(nullptr),
        scene.cellCount(), HasMean{nullptr, nullptr, 0.0}));
    scanBytes = std::max(scanBytes, selectBytes);  // one temporary serves both
    const std::size_t keyBytes = keys_.growthBytes(plan.subpixelCount());
    const std::size_t tiles = tileCount(plan);
    std::size_t needed = keyBytes + liveCells_.growthBytes(cells) + liveMeans_.growthBytes(cells) +
                         drawnCells_.growthBytes(cells) + drawnCounts_.growthBytes(cells) +
                         drawnOffsets_.growthBytes(cells + 1) + tileStamps_.growthBytes(tiles) +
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
    if (tileStamps_.growthBytes(tiles) > 0) {
      tileStamps_.reserve(tiles);
      PBVR_CUDA_CHECK(
          cudaMemsetAsync(tileStamps_.data(), 0, tiles * sizeof(std::uint32_t), stream_));
      tileStamp_ = 0;
    }
    liveCells_.reserve(cells);
    liveMeans_.reserve(cells);
    drawnCells_.reserve(cells);
    drawnCounts_.reserve(cells);
    drawnOffsets_.reserve(cells + 1);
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
  DeviceBuffer<std::uint64_t> keys_;
  // Leading keys known to be kEmptyKey: superimpose empties what it reads.
  std::size_t emptyKeys_ = 0;
  DeviceBuffer<std::uint32_t> tileStamps_;  // TileMarks
  std::uint32_t tileStamp_ = 0;
  // The live cells (their number is totals_[kLiveCount]) and their means;
  // the cells that drew candidates (totals_[kDrawnCount]), their counts and
  // the first candidate of each (+ the total).
  DeviceBuffer<std::int64_t> liveCells_, drawnCells_;
  DeviceBuffer<PoissonMean> liveMeans_;
  DeviceBuffer<std::uint64_t> drawnCounts_, drawnOffsets_;
  std::int64_t hostLiveCount_ = 0;  // valid while the means are held
  DeviceBuffer<unsigned char> scanTemp_;
  std::size_t scanBytes_ = 0;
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
