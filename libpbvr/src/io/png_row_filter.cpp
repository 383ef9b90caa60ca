#include "io/png_row_filter.hpp"

#include <cstdlib>
#include <cstring>
#include <utility>

namespace pbvr::detail {
namespace {

constexpr std::size_t kBpp = kPngBytesPerPixel;

// The predictor of the Paeth filter: whichever of left, up and upper-left is
// closest to left + up - upperLeft, ties going in that order.
std::uint8_t paethPredictor(int left, int up, int upperLeft) {
  const int estimate = left + up - upperLeft;
  const int toLeft = std::abs(estimate - left);
  const int toUp = std::abs(estimate - up);
  const int toUpperLeft = std::abs(estimate - upperLeft);
  if (toLeft <= toUp && toLeft <= toUpperLeft) return static_cast<std::uint8_t>(left);
  if (toUp <= toUpperLeft) return static_cast<std::uint8_t>(up);
  return static_cast<std::uint8_t>(upperLeft);
}

// Filtered bytes are differences modulo 256; read as signed bytes, their
// magnitudes say how far the prediction was off.
std::uint64_t signedMagnitudeSum(const std::uint8_t* bytes, std::size_t size) {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < size; ++i) sum += bytes[i] < 128 ? bytes[i] : 256 - bytes[i];
  return sum;
}

}  // namespace

void filterPngRow(PngRowFilter filter, const std::uint8_t* row, const std::uint8_t* prior,
                  std::size_t size, std::uint8_t* out) {
  // The first pixel has no left neighbour: the specification reads it as 0.
  const std::size_t first = size < kBpp ? size : kBpp;
  switch (filter) {
    case PngRowFilter::None:
      std::memcpy(out, row, size);
      return;
    case PngRowFilter::Sub:
      std::memcpy(out, row, first);
      for (std::size_t i = kBpp; i < size; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - row[i - kBpp]);
      return;
    case PngRowFilter::Up:
      for (std::size_t i = 0; i < size; ++i) out[i] = static_cast<std::uint8_t>(row[i] - prior[i]);
      return;
    case PngRowFilter::Average:
      for (std::size_t i = 0; i < first; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - (prior[i] >> 1));
      for (std::size_t i = kBpp; i < size; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - ((row[i - kBpp] + prior[i]) >> 1));
      return;
    case PngRowFilter::Paeth:
      for (std::size_t i = 0; i < first; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - prior[i]);  // predictor(0, up, 0) = up
      for (std::size_t i = kBpp; i < size; ++i)
        out[i] = static_cast<std::uint8_t>(
            row[i] - paethPredictor(row[i - kBpp], prior[i], prior[i - kBpp]));
      return;
  }
}

PngRowFilter filterPngRowAdaptively(const std::uint8_t* row, const std::uint8_t* prior,
                                    std::size_t size, std::uint8_t* out, std::uint8_t* scratch) {
  // The best output so far and the candidate swap buffers instead of copying.
  std::uint8_t* bestBytes = out;
  std::uint8_t* candidate = scratch;
  PngRowFilter best = PngRowFilter::None;
  filterPngRow(best, row, prior, size, bestBytes);
  std::uint64_t bestSum = signedMagnitudeSum(bestBytes, size);
  for (int type = 1; type < kPngRowFilterCount; ++type) {
    const auto filter = static_cast<PngRowFilter>(type);
    filterPngRow(filter, row, prior, size, candidate);
    const std::uint64_t sum = signedMagnitudeSum(candidate, size);
    if (sum < bestSum) {
      bestSum = sum;
      best = filter;
      std::swap(bestBytes, candidate);
    }
  }
  if (bestBytes != out) std::memcpy(out, bestBytes, size);
  return best;
}

}  // namespace pbvr::detail
