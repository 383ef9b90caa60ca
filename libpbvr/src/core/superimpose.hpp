// pbvr: from subpixel keys to pixels (seed, Section 3.3 and Eq. 9).
//
// Each pixel averages its l x l subpixels: a subpixel a particle hit gives that
// particle's colour, an empty one the background. Depth enhancement scales a
// particle's colour by 1 - strength * z, z in [0, 1] between the nearest and
// the farthest depth of the mesh's bounding sphere, so that far particles are
// darker. The optional Gaussian is a 3x3 binomial filter over the pixels.
#pragma once

#include <cstdint>

#include "core/bits.hpp"
#include "core/hd.hpp"
#include "core/key.hpp"
#include "core/particle.hpp"
#include "core/tf_lookup.hpp"
#include "pbvr/color.hpp"

namespace pbvr::detail {

struct SuperimposeView {
  int width, height, level;  // image size in pixels, subpixel level l
  Rgba background;
  ClassificationMode classification;
  TfView tf;
  int depthEnhancement;  // 0 or 1
  float depthStrength;
  float depthNear;      // depth mapped to z = 0
  float depthInvRange;  // 1 / (far depth - near depth)
};

PBVR_HD inline float depthFactor(const SuperimposeView& v, float depth) {
  float z = (depth - v.depthNear) * v.depthInvRange;
  z = z > 0.0f ? z : 0.0f;
  z = z < 1.0f ? z : 1.0f;
  return 1.0f - v.depthStrength * z;
}

/// A pixel from the colour sums of its `hits` subpixels with a particle; the
/// others show the background.
PBVR_HD inline Rgba pixelFromSums(const SuperimposeView& v, float r, float g, float b, int hits) {
  const int l = v.level;
  const float empty = static_cast<float>(l * l - hits);
  const float count = static_cast<float>(l * l);
  return {(r + empty * v.background.r) / count, (g + empty * v.background.g) / count,
          (b + empty * v.background.b) / count, static_cast<float>(hits) / count};
}

/// A pixel no particle landed in: the same bits superimposePixel gives it.
PBVR_HD inline Rgba emptyPixel(const SuperimposeView& v) {
  return pixelFromSums(v, 0.0f, 0.0f, 0.0f, 0);
}

/// Pixel (x, y); `keys` holds W*l x H*l keys, row-major.
PBVR_HD inline Rgba superimposePixel(const std::uint64_t* keys, const SuperimposeView& v, int x,
                                     int y) {
  const int l = v.level;
  const std::uint64_t rowLength = static_cast<std::uint64_t>(v.width) * l;
  float r = 0.0f, g = 0.0f, b = 0.0f;
  float scalarSum = 0.0f, factorSum = 0.0f;
  int hits = 0;
  for (int sy = 0; sy < l; ++sy) {
    const std::uint64_t row = (static_cast<std::uint64_t>(y) * l + sy) * rowLength;
    for (int sx = 0; sx < l; ++sx) {
      const std::uint64_t key = keys[row + static_cast<std::uint64_t>(x) * l + sx];
      if (key == kEmptyKey) continue;
      ++hits;
      const float factor = v.depthEnhancement ? depthFactor(v, keyDepth(key)) : 1.0f;
      const std::uint32_t payload = keyPayload(key);
      if (v.classification == kPre) {
        r += factor * unpackChannel8(payload, 0);
        g += factor * unpackChannel8(payload, 1);
        b += factor * unpackChannel8(payload, 2);
      } else if (v.classification == kPost) {
        const Rgba c = lookupTf(v.tf, bitsToFloat(payload));
        r += factor * c.r;
        g += factor * c.g;
        b += factor * c.b;
      } else {
        scalarSum += bitsToFloat(payload);
        factorSum += factor;
      }
    }
  }
  if (v.classification == kPixel && hits > 0) {
    // Pixel classification: the TF colour of the pixel's mean scalar, for
    // every subpixel that holds a particle.
    const Rgba c = lookupTf(v.tf, scalarSum / static_cast<float>(hits));
    r = c.r * factorSum;
    g = c.g * factorSum;
    b = c.b * factorSum;
  }
  return pixelFromSums(v, r, g, b, hits);
}

/// 3x3 binomial filter at (x, y), edges clamped.
PBVR_HD inline Rgba gaussianPixel(const Rgba* image, int width, int height, int x, int y) {
  const float weights[3] = {1.0f, 2.0f, 1.0f};
  Rgba sum{0.0f, 0.0f, 0.0f, 0.0f};
  for (int dy = -1; dy <= 1; ++dy) {
    int yy = y + dy;
    yy = yy < 0 ? 0 : (yy >= height ? height - 1 : yy);
    for (int dx = -1; dx <= 1; ++dx) {
      int xx = x + dx;
      xx = xx < 0 ? 0 : (xx >= width ? width - 1 : xx);
      const float w = weights[dy + 1] * weights[dx + 1];
      const Rgba& p = image[static_cast<std::uint64_t>(yy) * width + xx];
      sum.r += w * p.r;
      sum.g += w * p.g;
      sum.b += w * p.b;
      sum.a += w * p.a;
    }
  }
  const float norm = 1.0f / 16.0f;
  return {sum.r * norm, sum.g * norm, sum.b * norm, sum.a * norm};
}

/// Pre-classification: the TF applied at a vertex.
PBVR_HD inline Rgba classifyVertex(const TfView& tf, float scalar) {
  return lookupTf(tf, scalar);
}

}  // namespace pbvr::detail
