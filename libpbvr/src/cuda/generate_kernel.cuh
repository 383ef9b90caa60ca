// pbvr: particle generation and projection on the device.
//
// Thread mapping for particle generation: each thread takes a run of
// kCandidatesPerThread consecutive candidates of the frame, in a persistent
// grid whose blocks take steps of such runs from a counter, finds the cell
// of its first by binary search in the prefix sum of the counts (laid out as
// the counts are drawn, for the "live" cells only, those whose mean is above
// zero, which are compacted when the means are made: cells the TF leaves
// empty cost nothing, not even in the budgets of the next seeds), and walks
// on through the cells its run covers, loading each cell's corners once. One
// thread per cell would leave a warp waiting for its largest cell (real
// meshes have cell volumes, hence counts, spread over orders of magnitude),
// and one thread per candidate loads the corners once per candidate; runs of
// equal length give every thread the same work and load a cell once per run.
// The lanes of a warp step through their runs in lockstep, so only the (rare)
// cell changes and the emitted candidates' projection diverge.
#pragma once

#include <cstdint>

#include "core/particle.hpp"
#include "cuda/device_frame.cuh"

namespace pbvr::detail {

// Generation: blocks of 128 with at most 102 registers a thread, so that 5
// are resident per SM (20 warps). The kernel is bound by the latency of its
// loads and atomics; 256-thread blocks at 96 registers fit only 2 (16
// warps), and capping at 80 or 64 registers spills (H200, bench_render:
// generate 0.445 ms on Dragon with 256 x 2, 0.399 with 128 x 5).
constexpr int kGenerateBlock = 128, kGenerateBlocksPerSm = 5;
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

/// offsets[k] = first candidate of slot k (SlotCounter); offsets[slots] =
/// total. Returns the largest k in [lo, hi] with offsets[k] <= candidate:
/// the slot of the cell that holds it (given offsets[lo] <= candidate). For
/// the offsets in global memory (past a block's window) and those in the
/// window, whose indices fit an int.
template <typename Index>
__device__ Index findSlot(const std::uint64_t* offsets, Index lo, Index hi,
                          std::uint64_t candidate) {
  while (lo < hi) {
    const Index mid = (lo + hi + 1) / 2;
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

__device__ void addWarpSum(unsigned long long value, unsigned long long* target) {
  for (int offset = 16; offset > 0; offset /= 2)
    value += __shfl_down_sync(0xffffffffu, value, offset);
  if ((threadIdx.x & 31) == 0 && value != 0) atomicAdd(target, value);
}

/// Adds to totals[kEmitted], [kProjected] and [kCulled]; sets [kGenerated].
/// One instance per mode, as on the CPU: the mode branches fold away.
template <ClassificationMode Classification, DensityMode Density>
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
  // Each block takes its first step (span candidates) by its index and each
  // next one from a counter, so that blocks that finish early take more.
  // Dealt out in turn, steps left the SMs idle in 11% of the cycles (Nsight
  // Compute), and Dragon's generation took 0.403 ms, against 0.363 now (H100).
  // A third warp fetches the next step while the two search.
  __shared__ std::uint64_t nextStep;
  for (std::uint64_t step = blockIdx.x; step * span < total;) {
    const std::uint64_t base = step * span;
    const std::uint64_t last = (base + span < total ? base + span : total) - 1;
    unsigned long long taken = 0;
    if (threadIdx.x < 64) {
      const int forLast = threadIdx.x >> 5;
      const std::int64_t s = warpFindSlot(offsets, 0, slots - 1, forLast ? last : base);
      if ((threadIdx.x & 31) == 0) stepSlots[forLast] = s;
    } else if (threadIdx.x == 64) {
      taken = atomicAdd(&totals[kStepsTaken], 1ull);
    }
    __syncthreads();
    // Written after this barrier, read after the step's last: no thread
    // can rewrite it before every thread has read it.
    if (threadIdx.x == 64) nextStep = gridDim.x + taken;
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
      std::int64_t slot = g < window[kWindow] ? first + findSlot(window, 0, kWindow - 1, g)
                                              : findSlot(offsets, first + kWindow, lastSlot, g);
      std::int64_t cell = slotCells[slot];
      std::uint64_t cellStart = offsetOf(slot), cellEnd = offsetOf(slot + 1);
      CellData data = loadCell(scene, cell, Classification);
      std::uint64_t id = globalCellId(scene, cell);  // keys the random numbers
      bool skip = cellCulled(data, frame);
      while (g < end) {
        if (g >= cellEnd) {  // on to the next cell
          ++slot;
          cellStart = cellEnd;
          cellEnd = offsetOf(slot + 1);
          cell = slotCells[slot];
          data = loadCell(scene, cell, Classification);
          id = globalCellId(scene, cell);
          skip = cellCulled(data, frame);
        }
        if (skip) {
          const std::uint64_t stop = cellEnd < end ? cellEnd : end;
          culled += static_cast<unsigned>(stop - g);
          g = stop;
          continue;
        }
        const ParticleResult p = sampleParticle(data, frame, id, g - cellStart);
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
    step = nextStep;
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

}  // namespace pbvr::detail
