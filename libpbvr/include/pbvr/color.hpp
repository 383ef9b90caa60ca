// pbvr: the RGBA colour type shared by the API and the kernels.
#pragma once

namespace pbvr {

/// Linear RGBA, each channel nominally in [0, 1].
struct Rgba {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 0.0f;
  bool operator==(const Rgba&) const = default;
};

}  // namespace pbvr
