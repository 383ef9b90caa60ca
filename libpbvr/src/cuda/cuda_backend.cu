// pbvr: the CUDA backend: the core functions launched as kernels.
//
// Thread mapping for particle generation: each thread takes a run of
// kCandidatesPerThread consecutive candidates of the frame, in a persistent
// grid-stride loop, finds the cell of its first by binary search in the
// prefix sum of the counts (laid out as the counts are drawn, for the "live"
// cells only, those whose mean is above zero, which are compacted when the
// means are made: cells the TF leaves empty cost nothing, not even in the
// budgets of the next seeds), and walks on through the cells its run covers,
// loading each cell's corners once. One thread per cell would leave a warp
// waiting for its largest cell (real meshes have cell volumes, hence counts,
// spread over orders of magnitude), and one thread per candidate loads the
// corners once per candidate; runs of equal length give every thread the
// same work and load a cell once per run.
// The lanes of a warp step through their runs in lockstep, so only the (rare)
// cell changes and the emitted candidates' projection diverge.
#include <cuda_runtime.h>

#include <thrust/iterator/counting_iterator.h>
#include <cub/device/device_select.cuh>

#include <bit>
#include <chrono>
#include <cstring>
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
// step of kGenerateBlock runs stays balanced across the grid. A frame with
// fewer candidates than 16 per resident thread takes shorter runs, so that
// every thread has some and none waits through a chain of 16.
constexpr int kCandidatesPerThread = 16;
// TF tables up to this many entries are staged in shared memory (16 KiB).
constexpr int kSharedTfEntries = 1024;
// Offsets a generate block stages in shared memory for its threads'
// searches: a step of kGenerateBlock runs of 16 spans this many slots only
// where cells hold four candidates or fewer.
constexpr int kWindow = 4 * kGenerateBlock;
// Screen tiles of 32 x 32 subpixels record whether a particle landed in
// them this frame, so that superimpose reads (and empties) only those.
constexpr int kTileShift = 5;

// The frame's totals on the device, handed to the host in one piece:
// generated, emitted, projected and culled; two pairs of count words (the
// slot counter, SlotCounter, and whether it overflowed), which stay while the
// counts do; the bound sum (high, low words), which stays while the bounds
// do; the number of live cells, which stays while the means do.
constexpr int kGenerated = 0, kEmitted = 1, kProjected = 2, kCulled = 3, kCountWords = 4,
              kBoundSum = 8, kLiveCount = 10, kTotals = 11;
// Counts drawn anew use the other pair of count words than the counts before,
// which the frame before emptied: every frame's superimpose empties the
// generate counters and the pair not in use, so that no frame needs a
// memset of its own.
constexpr int kSlots = 0, kCountsOverflowed = 1;
__host__ __device__ constexpr int countWords(int pair) {
  return kCountWords + 2 * pair;
}

/// The counts laid out as they are drawn, with no scan: the warps' cells
/// that drew candidates take the next slots and the next range of
/// candidates together, in one 64-bit atomicAdd on a counter that holds the
/// slots in its high bits and the candidates in its low `candidateBits`. So
/// the slots' first candidates (offsets) rise with the slot: they are the
/// prefix sum generation searches.
struct SlotCounter {
  int candidateBits;
  /// What the slots of a mesh of `cells` leave for the candidates (44 bits
  /// for 600,000 cells, 37 for 100 million).
  static SlotCounter forCells(std::int64_t cells) {
    return {64 - static_cast<int>(std::bit_width(static_cast<std::uint64_t>(cells) + 1))};
  }
  PBVR_HD std::uint64_t candidateMask() const { return (std::uint64_t{1} << candidateBits) - 1; }
  PBVR_HD std::uint64_t candidates(std::uint64_t counter) const {
    return counter & candidateMask();
  }
  PBVR_HD std::int64_t slots(std::uint64_t counter) const {
    return static_cast<std::int64_t>(counter >> candidateBits);
  }
  PBVR_HD std::uint64_t add(unsigned slots, std::uint64_t candidates) const {
    return (static_cast<std::uint64_t>(slots) << candidateBits) + candidates;
  }
};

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

/// The seed's counts of the live cells, laid out in slots as SlotCounter
/// describes (count words zero before). Only cells that drew take a slot,
/// so that generation meets no empty cell (small cells draw none for most
/// seeds). The slots' order is the warps' and does not matter: a candidate
/// depends only on (seed, cell, index), and the nearest particle wins a
/// subpixel in any order of the atomics.
__global__ void drawCountsKernel(const PoissonMean* means, const std::int64_t* liveCells,
                                 std::uint64_t seed, SlotCounter counter, std::int64_t slotCapacity,
                                 std::int64_t* slotCells, std::uint64_t* offsets,
                                 const unsigned long long* liveCount, unsigned long long* counts) {
  const auto lives = static_cast<std::int64_t>(*liveCount);
  const int lane = threadIdx.x & 31;
  // Every lane takes every step, as the shuffles need (blockDim.x is a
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
    std::uint64_t upTo = count;  // the counts of lanes 0..lane
    for (int d = 1; d < 32; d *= 2) {
      const std::uint64_t before = __shfl_up_sync(0xffffffffu, upTo, d);
      if (lane >= d) upTo += before;
    }
    const std::uint64_t warpCount = __shfl_sync(0xffffffffu, upTo, 31);
    unsigned long long before = 0;
    if (lane == 0) before = atomicAdd(&counts[kSlots], counter.add(__popc(drew), warpCount));
    before = __shfl_sync(0xffffffffu, before, 0);
    const std::uint64_t first = counter.candidates(before);
    const std::int64_t firstSlot = counter.slots(before);
    // A carry out of the candidates' bits corrupts the slots: nothing is
    // written past them, generation stops, and the host reports it.
    if (first + warpCount > counter.candidateMask() || firstSlot + __popc(drew) > slotCapacity) {
      if (lane == 0) counts[kCountsOverflowed] = 1;
      continue;
    }
    if (count > 0) {
      const std::int64_t slot = firstSlot + __popc(drew & ((1u << lane) - 1u));
      slotCells[slot] = cell;
      offsets[slot] = first + upTo - count;
    }
    // The end of the warp's range: the first offset of the warp that takes
    // the next slots, which writes the same value there; after the last
    // slot, the total.
    if (lane == 31) offsets[firstSlot + __popc(drew)] = first + warpCount;
  }
}

__global__ void classifyKernel(TfView tf, const float* scalar, std::int64_t points, Rgba* color) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    color[p] = classifyVertex(tf, scalar[p]);
}

/// offsets[k] = first candidate of slot k (SlotCounter); offsets[slots] =
/// total. Returns the largest k in [lo, hi] with offsets[k] <= candidate:
/// the slot of the cell that holds it. Used only past a block's window.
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

/// One warp's search for the slot in [lo, hi] that holds `candidate` (the
/// largest k with offsets[k] <= candidate), given offsets[lo] <= candidate <
/// offsets[hi + 1]: each round, the lanes probe 32 evenly spaced offsets, and
/// the count of those at or below the candidate narrows the range 32-fold
/// (four rounds for a million cells). Every lane gets the answer.
__device__ std::int64_t warpFindSlot(const std::uint64_t* offsets, std::int64_t lo, std::int64_t hi,
                                     std::uint64_t candidate) {
  const int lane = threadIdx.x & 31;
  while (lo < hi) {
    const std::int64_t width = hi - lo;
    // Probe j of 1..32: non-decreasing, the last is hi. The probes at or
    // below the candidate are the first `below`, and the one after them is
    // above it, so it is past probe(below): the range stays ordered.
    auto probe = [&](std::int64_t j) { return lo + width * j / 32; };
    const int below = __popc(__ballot_sync(0xffffffffu, offsets[probe(lane + 1)] <= candidate));
    const std::int64_t newLo = below == 0 ? lo : probe(below);
    hi = below == 32 ? hi : probe(below + 1) - 1;
    lo = newLo;
  }
  return lo;
}

/// offsets[k] for the shared window, which may reach past the list's end.
__device__ std::uint64_t windowOffset(const std::uint64_t* offsets, std::int64_t slots,
                                      std::int64_t k) {
  return k <= slots ? offsets[k] : ~std::uint64_t{0};
}

/// The largest j < kWindow with window[j] <= candidate, given window[0] <=
/// candidate < window[kWindow].
__device__ int findInWindow(const std::uint64_t* window, std::uint64_t candidate) {
  int lo = 0, hi = kWindow - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (window[mid] <= candidate)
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
    generateKernel(SceneView scene, ParticleFrame frame, SlotCounter counter,
                   const std::int64_t* slotCells, const std::uint64_t* offsets, std::uint64_t* keys,
                   TileMarks marks, const unsigned long long* counts, unsigned long long* totals) {
  frame.classification = Classification;
  frame.density = Density;
  const std::uint64_t counted = counts[kSlots];
  const std::int64_t slots = counter.slots(counted);
  const std::uint64_t total = counts[kCountsOverflowed] != 0 ? 0 : counter.candidates(counted);
  const std::uint64_t threads = static_cast<std::uint64_t>(gridDim.x) * kGenerateBlock;
  const std::uint64_t perThread = (total + threads - 1) / threads;
  const std::uint64_t run =
      perThread < kCandidatesPerThread ? (perThread > 0 ? perThread : 1) : kCandidatesPerThread;
  const std::uint64_t span = kGenerateBlock * run;
  if (blockIdx.x == 0 && threadIdx.x == 0) totals[kGenerated] = total;
  // A frame with fewer candidates than the grid has threads leaves blocks
  // without any: they leave before staging the TF.
  if (blockIdx.x * span >= total) return;
  // The TF is read by every candidate: from shared memory, not through L1.
  __shared__ Rgba sharedTf[kSharedTfEntries];
  if (frame.tf.size <= kSharedTfEntries) {
    for (int i = threadIdx.x; i < frame.tf.size; i += blockDim.x) sharedTf[i] = frame.tf.table[i];
    frame.tf.table = sharedTf;
  }
  // Each thread's emitted, projected and culled candidates, in shared
  // memory: a step's (16 candidates at most) are counted in 32-bit
  // registers and added here, which leaves the loop its registers.
  __shared__ unsigned long long threadTotals[3][kGenerateBlock];
  for (auto& row : threadTotals) row[threadIdx.x] = 0;
  // A block's step covers few cells. Two warps find the slots of its first
  // and last candidate (each probing 32 offsets a round), and the first
  // stages the offsets from the first slot on in shared memory, where each
  // thread finds its own in a few steps. (Two threads searching one probe at
  // a time cost some twenty dependent loads before any candidate could
  // start; the whole block probing costs more barriers than it saves.)
  __shared__ std::uint64_t window[kWindow + 1];
  __shared__ std::int64_t stepSlots[2];
  for (std::uint64_t base = blockIdx.x * span; base < total; base += gridDim.x * span) {
    const std::uint64_t last = (base + span < total ? base + span : total) - 1;
    if (threadIdx.x < 64) {
      const int forLast = threadIdx.x >> 5;
      const std::int64_t s = warpFindSlot(offsets, 0, slots - 1, forLast ? last : base);
      if ((threadIdx.x & 31) == 0) stepSlots[forLast] = s;
    }
    __syncthreads();
    const std::int64_t first = stepSlots[0], lastSlot = stepSlots[1];
    for (int i = threadIdx.x; i <= kWindow; i += kGenerateBlock)
      window[i] = windowOffset(offsets, slots, first + i);
    __syncthreads();  // also orders the shared TF before its first use
    // The offset of slot k, k >= first.
    auto offsetOf = [&](std::int64_t k) {
      return k - first <= kWindow ? window[k - first] : offsets[k];
    };
    unsigned emitted = 0, projected = 0, culled = 0;
    std::uint64_t g = base + threadIdx.x * run;
    const std::uint64_t end = g + run < total ? g + run : total;
    if (g < end) {
      std::int64_t slot = g < window[kWindow] ? first + findInWindow(window, g)
                                              : findCell(offsets, first + kWindow, lastSlot, g);
      std::int64_t cell = slotCells[slot];
      std::uint64_t cellStart = offsetOf(slot), cellEnd = offsetOf(slot + 1);
      CellData data = loadCell(scene, cell, Classification);
      bool skip = cellCulled(data, frame);
      while (g < end) {
        if (g >= cellEnd) {  // on to the next cell
          ++slot;
          cellStart = cellEnd;
          cellEnd = offsetOf(slot + 1);
          cell = slotCells[slot];
          data = loadCell(scene, cell, Classification);
          skip = cellCulled(data, frame);
        }
        if (skip) {
          const std::uint64_t stop = cellEnd < end ? cellEnd : end;
          culled += static_cast<unsigned>(stop - g);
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
    threadTotals[0][threadIdx.x] += emitted;
    threadTotals[1][threadIdx.x] += projected;
    threadTotals[2][threadIdx.x] += culled;
    __syncthreads();  // the window is rewritten in the next step
  }
  addWarpSum(threadTotals[0][threadIdx.x], &totals[kEmitted]);
  addWarpSum(threadTotals[1][threadIdx.x], &totals[kProjected]);
  addWarpSum(threadTotals[2][threadIdx.x], &totals[kCulled]);
}

using GenerateKernel = void (*)(SceneView, ParticleFrame, SlotCounter, const std::int64_t*,
                                const std::uint64_t*, std::uint64_t*, TileMarks,
                                const unsigned long long*, unsigned long long*);
constexpr GenerateKernel kGenerateKernels[3][2] = {
    {generateKernel<kPost, kPaperDensity>, generateKernel<kPost, kOpacityDensity>},
    {generateKernel<kPre, kPaperDensity>, generateKernel<kPre, kOpacityDensity>},
    {generateKernel<kPixel, kPaperDensity>, generateKernel<kPixel, kOpacityDensity>}};
/// Reads only the subpixels of tiles a particle landed in, and empties those
/// that hold one for the next frame: the keys are read here anyway, and
/// writing them back costs less than a separate clear pass. With
/// `keepEmpty` (the previous frame completed, into this image, with this
/// frame's empty pixel), a pixel that no particle reached in either frame
/// already holds the empty pixel and is not written again. The kernels
/// that count are done, so it also hands the frame's totals to the host's
/// mapped memory, which costs no copy of its own, and empties the counters
/// for the next frame (the count words of the pair not in use, too).
__global__ void superimposeKernel(std::uint64_t* keys, SuperimposeView view, TileMarks marks,
                                  bool keepEmpty, Rgba* image, unsigned long long* totals,
                                  int countPair, std::uint64_t* hostTotals) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x;
  const int y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x == 0 && y == 0) {
    for (int k = 0; k < kTotals; ++k) hostTotals[k] = totals[k];
    totals[kEmitted] = totals[kProjected] = totals[kCulled] = 0;
    totals[countWords(1 - countPair) + kSlots] = 0;
    totals[countWords(1 - countPair) + kCountsOverflowed] = 0;
  }
  if (x >= view.width || y >= view.height) return;
  const int l = view.level;
  bool marked = false, markedBefore = false;
  for (int ty = (y * l) >> kTileShift; ty <= (y * l + l - 1) >> kTileShift; ++ty)
    for (int tx = (x * l) >> kTileShift; tx <= (x * l + l - 1) >> kTileShift; ++tx) {
      const std::uint32_t stamp = marks.stamps[ty * marks.tilesX + tx];
      marked |= stamp == marks.stamp;
      markedBefore |= stamp == marks.stamp - 1;
    }
  Rgba* pixel = image + static_cast<std::uint64_t>(y) * view.width + x;
  if (!marked) {
    if (!keepEmpty || markedBefore) *pixel = emptyPixel(view);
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

/// What a frame's superimpose leaves in its image: every pixel that no
/// particle reached holds `empty`.
struct WrittenImage {
  Rgba* target = nullptr;
  int width = 0, height = 0, level = 0;
  Rgba empty{};
  std::uint32_t stamp = 0;  // the frame's TileMarks stamp; 0: none
  /// Whether `next`, the frame after this one, finds the empty pixels of
  /// its own in the image (the tiles' stamps tell which pixels this frame
  /// left empty).
  bool precedes(const WrittenImage& next) const {
    return stamp != 0 && stamp + 1 == next.stamp && target == next.target && width == next.width &&
           height == next.height && level == next.level &&
           std::memcmp(&empty, &next.empty, sizeof(Rgba)) == 0;
  }
};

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
    // Mapped: the superimpose kernel writes the totals straight to the host.
    PBVR_CUDA_CHECK(
        cudaHostAlloc(&hostTotals_, kTotals * sizeof(std::uint64_t), cudaHostAllocMapped));
    PBVR_CUDA_CHECK(cudaHostGetDevicePointer(&mappedTotals_, hostTotals_, 0));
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
      std::size_t selectBytes = selectBytes_;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          selectTemp_.data(), selectBytes, thrust::counting_iterator<std::int64_t>(0),
          liveCells_.data(), totals_.data() + kLiveCount, cells,
          HasMean{volume_.data(), cellBound_.data(), plan.candidatesPerBoundVolume}, stream_));
      liveMeansKernel<<<gridCells, kBlock, 0, stream_>>>(
          plan.density, liveCells_.data(), totals_.data() + kLiveCount, volume_.data(),
          cellBound_.data(), plan.candidatesPerBoundVolume, totals_.data() + kBoundSum,
          plan.particleBudget, liveMeans_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    // The generate kernel's counters start at zero, and so do the count words
    // when the counts are drawn anew: as the last frame's superimpose left
    // them, or (after a frame that failed, and at the first) from a memset.
    if (!countsHeld) countPair_ = 1 - countPair_;
    if (!countersEmptied_)
      PBVR_CUDA_CHECK(cudaMemsetAsync(
          totals_.data() + kEmitted, 0,
          (countsHeld ? 3 : kBoundSum - kEmitted) * sizeof(unsigned long long), stream_));
    countersEmptied_ = false;
    unsigned long long* counts = totals_.data() + countWords(countPair_);
    const SlotCounter counter = SlotCounter::forCells(cells);
    if (!countsHeld) {
      cache_.invalidateCounts();
      // Until the frame that compacts them ends, the host does not know how
      // many cells are live: that frame's grid is sized for all.
      const std::int64_t countItems = meansHeld ? hostLiveCount_ : cells;
      drawCountsKernel<<<blocksFor(countItems), kBlock, 0, stream_>>>(
          liveMeans_.data(), liveCells_.data(), plan.seed, counter,
          static_cast<std::int64_t>(std::min(slotCells_.capacity(), offsets_.capacity() - 1)),
          slotCells_.data(), offsets_.data(), totals_.data() + kLiveCount, counts);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    mark("budget");  // kept stages still report (0 ms), so every frame lists the same stages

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
        view, particleFrame, counter, slotCells_.data(), offsets_.data(), keys_.data(), marks,
        counts, totals_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("generate");

    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    const WrittenImage written{plan.gaussian ? unfiltered_.data() : image_.data(),
                               plan.width,
                               plan.height,
                               plan.level,
                               emptyPixel(superimpose),
                               tileStamp_};
    const bool keepEmpty = written_.precedes(written);
    const dim3 block2d(16, 16);
    const dim3 grid2d((plan.width + 15) / 16, (plan.height + 15) / 16);
    superimposeKernel<<<grid2d, block2d, 0, stream_>>>(keys_.data(), superimpose, marks, keepEmpty,
                                                       written.target, totals_.data(), countPair_,
                                                       mappedTotals_);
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
    mark("download");
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream_));
    emptyKeys_ = plan.subpixelCount();
    written_ = written;
    countersEmptied_ = true;
    if (!boundsHeld) cache_.boundsMade(inputs);
    if (!meansHeld) {
      cache_.meansMade(plan.particleBudget);
      hostLiveCount_ = static_cast<std::int64_t>(hostTotals_[kLiveCount]);
    }
    if (hostTotals_[countWords(countPair_) + kCountsOverflowed] != 0)  // counts not kept
      throw InvalidArgumentError(
          "the frame draws more than 2^" + std::to_string(counter.candidateBits) +
          " candidates, more than the CUDA backend can lay out for a mesh of " +
          std::to_string(cells) + " cells; lower the particle budget or the density");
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
    std::size_t selectBytes = 0;
    PBVR_CUDA_CHECK(cub::DeviceSelect::If(
        nullptr, selectBytes, thrust::counting_iterator<std::int64_t>(0),
        static_cast<std::int64_t*>(nullptr), static_cast<unsigned long long*>(nullptr),
        scene.cellCount(), HasMean{nullptr, nullptr, 0.0}));
    const std::size_t keyBytes = keys_.growthBytes(plan.subpixelCount());
    const std::size_t tiles = tileCount(plan);
    const std::size_t slots = cells;  // one for each cell that draws (SlotCounter)
    std::size_t needed = keyBytes + liveCells_.growthBytes(cells) + liveMeans_.growthBytes(cells) +
                         slotCells_.growthBytes(slots) + offsets_.growthBytes(slots + 1) +
                         tileStamps_.growthBytes(tiles) + selectTemp_.growthBytes(selectBytes) +
                         image_.growthBytes(pixels) +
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
    slotCells_.reserve(slots);
    offsets_.reserve(slots + 1);
    selectTemp_.reserve(selectBytes);
    selectBytes_ = selectBytes;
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
  // the slots of the counts (SlotCounter, the count words): each one's
  // cell and first candidate (+ the total).
  DeviceBuffer<std::int64_t> liveCells_, slotCells_;
  DeviceBuffer<PoissonMean> liveMeans_;
  DeviceBuffer<std::uint64_t> offsets_;
  std::int64_t hostLiveCount_ = 0;  // valid while the means are held
  int countPair_ = 0;               // the count words in use (countWords)
  bool countersEmptied_ = false;    // by the last frame, which completed
  DeviceBuffer<unsigned char> selectTemp_;
  std::size_t selectBytes_ = 0;
  DeviceBuffer<unsigned long long> totals_;
  std::uint64_t* hostTotals_ = nullptr;    // pinned, mapped
  std::uint64_t* mappedTotals_ = nullptr;  // hostTotals_ as the device sees it
  WrittenImage written_;                   // by the last frame that completed
  std::vector<Rgba> uploadedTf_;           // what tf_ holds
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
