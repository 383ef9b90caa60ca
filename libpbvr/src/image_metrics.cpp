#include "pbvr/image_metrics.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr {

ImageError compareImages(const Image& image, const Image& reference) {
  if (image.width != reference.width || image.height != reference.height)
    throw InvalidArgumentError("images differ in size: " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + " and " +
                               std::to_string(reference.width) + "x" +
                               std::to_string(reference.height));
  if (image.pixels.empty()) throw InvalidArgumentError("cannot compare empty images");
  double sum = 0.0, sumSquares = 0.0, maxAbs = 0.0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Rgba& a = image.pixels[i];
    const Rgba& b = reference.pixels[i];
    for (double d : {double(a.r) - b.r, double(a.g) - b.g, double(a.b) - b.b}) {
      sum += d;
      sumSquares += d * d;
      maxAbs = std::max(maxAbs, std::abs(d));
    }
  }
  const double n = 3.0 * static_cast<double>(image.pixels.size());
  ImageError error;
  const double mse = sumSquares / n;
  error.rmse = std::sqrt(mse);
  error.psnr = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  error.maxAbs = maxAbs;
  error.bias = sum / n;
  return error;
}

}  // namespace pbvr
