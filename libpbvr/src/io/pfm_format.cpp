// Portable float map (PFM, "PF": RGB, 32-bit floats, rows bottom to top):
// the lossless format for reference images and averaged frames, read by
// ImageMagick, GIMP and OpenCV.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "allocation_failure.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"

namespace pbvr {
namespace {

constexpr int kMaxSide = 32768;

}  // namespace

void writePfm(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    throw InvalidArgumentError("cannot write an empty or inconsistent image to " + path);
  std::vector<float> row(3 * static_cast<std::size_t>(image.width));
  std::ofstream file(path, std::ios::binary);
  if (!file) throw FileError("cannot create " + path);
  // A negative scale says little-endian, which is what this writes on every
  // platform pbvr supports (x86-64, aarch64).
  file << "PF\n" << image.width << ' ' << image.height << "\n-1.0\n";
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgba& p = image.at(x, y);
      row[3 * x] = p.r;
      row[3 * x + 1] = p.g;
      row[3 * x + 2] = p.b;
    }
    file.write(reinterpret_cast<const char*>(row.data()),
               static_cast<std::streamsize>(row.size() * sizeof(float)));
  }
  if (!file) throw FileError("cannot write " + path);
}

Image readPfm(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw FileError("cannot open " + path);
  std::string magic;
  long long width = 0, height = 0;
  double scale = 0.0;
  file >> magic >> width >> height >> scale;
  if (!file || magic != "PF")
    throw FileError(path + ": not an RGB portable float map (expected 'PF' and a header)");
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    throw FileError(path + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is out of range");
  if (!(scale < 0.0))
    throw FileError(path + ": big-endian PFM files (positive scale) are not supported");
  file.get();  // the single whitespace character after the scale
  // The pixels must be there before their memory is taken: a header alone
  // must not allocate gigabytes (found by fuzzing).
  const std::streampos pixelsStart = file.tellg();
  file.seekg(0, std::ios::end);
  const long long available = static_cast<long long>(file.tellg() - pixelsStart);
  file.seekg(pixelsStart);
  const long long needed = width * height * 3 * static_cast<long long>(sizeof(float));
  if (!file || available < needed)
    throw FileError(path + ": truncated: the " + std::to_string(width) + "x" +
                    std::to_string(height) + " image needs " + std::to_string(needed) +
                    " bytes of pixels, the file has " + std::to_string(available));
  Image image = detail::convertAllocationFailure(
      "the " + std::to_string(width) + "x" + std::to_string(height) + " image of " + path,
      [&] { return Image(static_cast<int>(width), static_cast<int>(height)); });
  std::vector<float> row(3 * static_cast<std::size_t>(width));
  for (long long y = height - 1; y >= 0; --y) {
    file.read(reinterpret_cast<char*>(row.data()),
              static_cast<std::streamsize>(row.size() * sizeof(float)));
    if (!file) throw FileError(path + ": truncated (fewer pixels than the header says)");
    for (long long x = 0; x < width; ++x) {
      const float r = row[3 * x], g = row[3 * x + 1], b = row[3 * x + 2];
      if (!(std::isfinite(r) && std::isfinite(g) && std::isfinite(b)))
        throw FileError(path + ": non-finite pixel value");
      image.at(static_cast<int>(x), static_cast<int>(y)) = {r, g, b, 1.0f};
    }
  }
  return image;
}

}  // namespace pbvr
