// pbvr: PNG row filters (PNG specification, section 9) for 8-bit RGBA rows.
//
// A filter replaces each byte by its difference from a prediction made of its
// left, upper and upper-left neighbours, so that the smooth gradients and flat
// backgrounds of a rendered image become runs of small numbers that deflate
// compresses well. The filters change the encoding only: a decoder undoes them
// exactly and gets the pixel bytes back.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pbvr::detail {

/// The five filter types of PNG filter method 0; the value is the filter
/// byte that starts a filtered scanline.
enum class PngRowFilter : std::uint8_t { None = 0, Sub = 1, Up = 2, Average = 3, Paeth = 4 };

inline constexpr int kPngRowFilterCount = 5;
inline constexpr std::size_t kPngBytesPerPixel = 4;  // 8-bit RGBA

/// Writes `size` filtered bytes of `row` to `out`. `prior` is the unfiltered
/// row above (all zeros for the first row, as the specification says); all
/// three hold `size` bytes, a multiple of kPngBytesPerPixel, and `out` overlaps
/// neither input.
void filterPngRow(PngRowFilter filter, const std::uint8_t* row, const std::uint8_t* prior,
                  std::size_t size, std::uint8_t* out);

/// Chooses the filter for `row` as libpng does by default: the one whose
/// output, read as signed bytes, has the smallest sum of magnitudes (a cheap
/// estimate of how well deflate will compress it), and writes that output to
/// `out`. `scratch` holds `size` bytes of working space. Returns the filter.
PngRowFilter filterPngRowAdaptively(const std::uint8_t* row, const std::uint8_t* prior,
                                    std::size_t size, std::uint8_t* out, std::uint8_t* scratch);

}  // namespace pbvr::detail
