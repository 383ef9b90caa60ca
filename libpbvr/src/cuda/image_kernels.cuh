// pbvr: from the subpixel keys to the image on the device: superimposing,
// the Gaussian, and what a frame leaves in the image for the next.
#pragma once

#include <cstdint>
#include <cstring>

#include "core/key.hpp"
#include "core/superimpose.hpp"
#include "cuda/device_frame.cuh"

namespace pbvr::detail {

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
    totals[kEmitted] = totals[kProjected] = totals[kCulled] = totals[kStepsTaken] = 0;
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

}  // namespace pbvr::detail
