// pbvr: float RGBA images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pbvr/color.hpp"

namespace pbvr {

/// A float RGBA image, row-major, row 0 at the top. RGB is composited over the
/// background; A is the fraction of the pixel's subpixels that a particle hit.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgba> pixels;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h) {}
  Rgba& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgba& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

/// A rectangle of pixels of an image: x, y its top-left pixel.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const PixelRect&) const = default;
};

/// The 8-bit value writePng writes for `v`: clamped to [0, 1], v * 255
/// rounded (in double), NaN to 0. Programs that show an image in 8 bits (the
/// viewer) use it too, so that what they show is what writePng writes.
std::uint8_t toByte(float v);

/// Writes an 8-bit RGBA PNG. Values are clamped to [0, 1] and written linearly
/// (v * 255, rounded): no sRGB curve is applied, as VTK and ParaView do for
/// their colour maps. Throws FileError if the file cannot be written.
void writePng(const std::string& path, const Image& image);

/// The PNG bytes that writePng would write.
std::vector<std::uint8_t> encodePng(const Image& image);

/// Writes RGB as a little-endian portable float map (.pfm), losslessly; alpha
/// is not stored. Throws FileError if the file cannot be written.
void writePfm(const std::string& path, const Image& image);
/// Reads what writePfm writes (alpha becomes 1). Throws FileError for a
/// missing, malformed, truncated or big-endian file.
Image readPfm(const std::string& path);

}  // namespace pbvr
