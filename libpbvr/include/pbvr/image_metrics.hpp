// pbvr: image error against a reference.
#pragma once

#include "pbvr/image.hpp"

namespace pbvr {

/// Errors over the R, G and B channels of every pixel (alpha is not compared:
/// it is the hit fraction, not a colour).
struct ImageError {
  double rmse = 0.0;    // sqrt(mean((image - reference)^2))
  double psnr = 0.0;    // 10 log10(1 / mse), for values in [0, 1]; +inf when equal
  double maxAbs = 0.0;  // max |image - reference|
  double bias = 0.0;    // mean(image - reference)
};

/// Throws InvalidArgumentError when the sizes differ or an image is empty.
ImageError compareImages(const Image& image, const Image& reference);

}  // namespace pbvr
