#include "pbvr/render_settings.hpp"

#include <cmath>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr {

void RenderSettings::validate() const {
  constexpr int kMaxSize = 32768;
  if (width <= 0 || height <= 0 || width > kMaxSize || height > kMaxSize)
    throw InvalidArgumentError("image size must be between 1x1 and 32768x32768, got " +
                               std::to_string(width) + "x" + std::to_string(height));
  if (subpixelLevel < 1 || subpixelLevel > 16)
    throw InvalidArgumentError("subpixel level must be in 1..16, got " +
                               std::to_string(subpixelLevel));
  for (float c : {background.r, background.g, background.b, background.a})
    if (!std::isfinite(c)) throw InvalidArgumentError("background colour must be finite");
  if (!(depthStrength >= 0.0f && depthStrength <= 1.0f))
    throw InvalidArgumentError("depth enhancement strength must be in [0, 1]");
  if (particleBudget > kMaxParticleBudget)
    throw InvalidArgumentError("particle budget must be at most 2^40 (" +
                               std::to_string(kMaxParticleBudget) + "), got " +
                               std::to_string(particleBudget));
  if (!(std::isfinite(unitDistance) && unitDistance > 0.0))
    throw InvalidArgumentError("unit distance must be finite and > 0, got " +
                               std::to_string(unitDistance));
  if (density != DensityModel::Paper && density != DensityModel::OpacityCorrect)
    throw InvalidArgumentError("unknown density model");
  if (imageMemory != ImageMemory::Host && imageMemory != ImageMemory::Device)
    throw InvalidArgumentError("unknown image memory");
  if (region != PixelRect{}) {
    const PixelRect& r = region;
    if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 ||
        static_cast<long long>(r.x) + r.width > width ||
        static_cast<long long>(r.y) + r.height > height)
      throw InvalidArgumentError("the region " + std::to_string(r.width) + "x" +
                                 std::to_string(r.height) + " at (" + std::to_string(r.x) + ", " +
                                 std::to_string(r.y) + ") is not inside the " +
                                 std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  if (threads < 0 || threads > kMaxThreads)
    throw InvalidArgumentError("thread count must be in 0.." + std::to_string(kMaxThreads) +
                               ", got " + std::to_string(threads));
}

}  // namespace pbvr
