// pbvr: the scene's vertices on the device: packed for the cells' loads,
// and classified by the TF for pre-classification.
#pragma once

#include <cstdint>

#include "core/particle.hpp"
#include "core/tf_lookup.hpp"

namespace pbvr::detail {

__global__ void packKernel(const float* px, const float* py, const float* pz, const float* scalar,
                           std::int64_t points, PackedPoint* packed) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    packed[p] = {px[p], py[p], pz[p], scalar[p]};
}

__global__ void classifyKernel(TfView tf, const float* scalar, std::int64_t points, Rgba* color) {
  for (std::int64_t p = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
       p < points; p += static_cast<std::int64_t>(gridDim.x) * blockDim.x)
    color[p] = classifyVertex(tf, scalar[p]);
}

}  // namespace pbvr::detail
