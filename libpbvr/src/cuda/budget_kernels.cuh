// pbvr: the budget on the device: the cells' bounds and their sum, the
// live cells' means, and each seed's counts, laid out for generation.
#pragma once

#include <cstdint>

#include "budget_inputs.hpp"
#include "core/budget.hpp"
#include "core/particle.hpp"
#include "core/poisson.hpp"
#include "cuda/device_frame.cuh"

namespace pbvr::detail {

/// The warp's 128-bit sums added into sum[0] (high word) and sum[1] (low
/// word) by its first lane: integer addition, so the total is the same in any
/// order, and a warp makes 2 atomics where each thread made 2 (a frame after
/// a field update spent 0.23 ms of its 0.29 ms budget stage on 584k cells'
/// atomics on one address, H200).
__device__ void addWarpSum128(Sum128 local, unsigned long long* sum) {
  for (int offset = 16; offset > 0; offset /= 2) {
    const std::uint64_t lo = __shfl_down_sync(0xffffffffu, local.lo, offset);
    const std::uint64_t hi = __shfl_down_sync(0xffffffffu, local.hi, offset);
    local.add(Sum128{hi, lo});
  }
  if ((threadIdx.x & 31) != 0) return;
  if (local.lo != 0) {
    const unsigned long long before = atomicAdd(&sum[1], local.lo);
    if (before + local.lo < before) atomicAdd(&sum[0], 1ull);
  }
  if (local.hi != 0) atomicAdd(&sum[0], local.hi);
}

/// First pass: each cell's bound, and the exact fixed-point sum of the cell
/// means (sum[0] = high word, sum[1] = low word). Every thread of the grid
/// reaches the warp's sum (no early exit).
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
  addWarpSum128(local, sum);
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
/// what their Poisson draws need that does not depend on the seed. A part of
/// a mesh (`domain.given`) scales by the whole mesh's sum instead of its own.
__global__ void liveMeansKernel(DensityMode density, const std::int64_t* liveCells,
                                const unsigned long long* liveCount, const double* volume,
                                const double* bound, double candidatesPerBoundVolume,
                                const unsigned long long* sum, DomainKey domain,
                                std::uint64_t budget, PoissonMean* means) {
  const double total = domain.given ? fixedTotal(domain.hi, domain.lo) : fixedTotal(sum[0], sum[1]);
  const double scale = density == kOpacityDensity ? budgetScale(total, budget) : 1.0;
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
                                 SceneView scene, std::uint64_t seed, SlotCounter counter,
                                 std::int64_t slotCapacity, std::int64_t* slotCells,
                                 std::uint64_t* offsets, const unsigned long long* liveCount,
                                 unsigned long long* counts) {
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
      count = poissonCount(means[k], seed, globalCellId(scene, cell));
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
    if (counter.carried(before, warpCount) || firstSlot + __popc(drew) > slotCapacity) {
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

}  // namespace pbvr::detail
