// Superimposing, depth enhancement and the Gaussian on hand-built buffers.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "core/key.hpp"
#include "core/superimpose.hpp"

namespace pbvr::detail {
namespace {

// A 2x1-pixel image at subpixel level 2: a 4x2 subpixel buffer.
struct Buffer {
  std::vector<std::uint64_t> keys = std::vector<std::uint64_t>(8, kEmptyKey);
  std::vector<Rgba> table = {{0, 0, 0, 1}, {1, 1, 1, 1}};  // grey ramp over [0, 1]
  SuperimposeView view{};

  Buffer(ClassificationMode classification) {
    view.width = 2;
    view.height = 1;
    view.level = 2;
    view.background = {0.0f, 0.0f, 1.0f, 1.0f};
    view.classification = classification;
    view.tf = {table.data(), 2, 0.0f, 1.0f};
    view.depthNear = 1.0f;
    view.depthInvRange = 0.5f;  // depths 1..3 map to z 0..1
    view.depthStrength = 0.5f;
  }
  void set(int sx, int sy, std::uint64_t key) { keys[sy * 4 + sx] = key; }
  Rgba pixel(int x) const { return superimposePixel(keys.data(), view, x, 0); }
};

TEST(Superimpose, AveragesSubpixelsOverTheBackground) {
  Buffer b(kPre);
  b.set(0, 0, makeKey(1.0f, packRgb8(1.0f, 0.0f, 0.0f)));
  b.set(1, 1, makeKey(2.0f, packRgb8(0.0f, 1.0f, 0.0f)));
  const Rgba p = b.pixel(0);
  EXPECT_FLOAT_EQ(p.r, 0.25f);
  EXPECT_FLOAT_EQ(p.g, 0.25f);
  EXPECT_FLOAT_EQ(p.b, 0.5f);  // two empty subpixels of blue background
  EXPECT_FLOAT_EQ(p.a, 0.5f);
  const Rgba empty = b.pixel(1);
  EXPECT_FLOAT_EQ(empty.b, 1.0f);
  EXPECT_FLOAT_EQ(empty.a, 0.0f);
}

TEST(Superimpose, AnEmptyPixelHasTheBitsOfOneWithoutParticles) {
  // The CUDA backend writes emptyPixel for screen tiles no particle reached,
  // without reading their keys: it must equal superimposing them exactly.
  for (const ClassificationMode classification : {kPost, kPre, kPixel})
    for (const int level : {1, 2, 3, 7})
      for (const Rgba background : {Rgba{0.1f, 0.7f, 1.0f / 3.0f, 1.0f}, Rgba{1, 1, 1, 0}}) {
        Buffer b(classification);
        b.view.level = level;
        b.view.background = background;
        b.view.depthEnhancement = 1;
        const std::vector<std::uint64_t> empty(static_cast<std::size_t>(2 * level * level),
                                               kEmptyKey);
        const Rgba expected = superimposePixel(empty.data(), b.view, 1, 0);
        const Rgba got = emptyPixel(b.view);
        EXPECT_EQ(std::memcmp(&expected, &got, sizeof(Rgba)), 0)
            << classification << ", level " << level;
      }
}

TEST(Superimpose, PostClassificationLooksUpTheParticleScalar) {
  Buffer b(kPost);
  for (int s = 0; s < 4; ++s) b.set(2 + s % 2, s / 2, makeKey(1.0f, floatBits(0.25f * s)));
  const Rgba p = b.pixel(1);
  EXPECT_FLOAT_EQ(p.r, (0.0f + 0.25f + 0.5f + 0.75f) / 4.0f);
  EXPECT_FLOAT_EQ(p.b, p.r);
  EXPECT_FLOAT_EQ(p.a, 1.0f);
}

TEST(Superimpose, PixelClassificationAppliesTheTfToTheMeanScalar) {
  std::vector<Rgba> vee = {{1, 1, 1, 1}, {0, 0, 0, 1}, {1, 1, 1, 1}};  // black at 1 only
  Buffer b(kPixel);
  b.view.tf = {vee.data(), 3, 0.0f, 1.0f};  // range [0, 2]
  b.set(0, 0, makeKey(1.0f, floatBits(0.0f)));
  b.set(1, 0, makeKey(1.0f, floatBits(2.0f)));
  // Mean scalar 1 -> black; post-classification colours each particle white.
  const Rgba p = b.pixel(0);
  EXPECT_FLOAT_EQ(p.r, 0.0f);
  EXPECT_FLOAT_EQ(p.a, 0.5f);
  b.view.classification = kPost;
  EXPECT_FLOAT_EQ(b.pixel(0).r, 0.5f);
}

TEST(Superimpose, DepthEnhancementDarkensFarParticles) {
  Buffer b(kPre);
  b.view.depthEnhancement = 1;
  for (int s = 0; s < 4; ++s) b.set(s % 2, s / 2, makeKey(1.0f + s * 0.5f, packRgb8(1, 1, 1)));
  // Depths 1, 1.5, 2, 2.5 -> z 0, .25, .5, .75 -> factors 1, .875, .75, .625.
  const Rgba p = b.pixel(0);
  EXPECT_FLOAT_EQ(p.r, (1.0f + 0.875f + 0.75f + 0.625f) / 4.0f);
  EXPECT_FLOAT_EQ(p.a, 1.0f);
  b.view.depthEnhancement = 0;
  EXPECT_FLOAT_EQ(b.pixel(0).r, 1.0f);
  b.view.depthEnhancement = 1;
  b.set(0, 0, makeKey(100.0f, packRgb8(1, 1, 1)));  // beyond the far depth: clamped
  EXPECT_FLOAT_EQ(b.pixel(0).r, (0.5f + 0.875f + 0.75f + 0.625f) / 4.0f);
}

TEST(Gaussian, SpreadsAnImpulseBinomially) {
  std::vector<Rgba> image(9, Rgba{0, 0, 0, 0});
  image[4] = {16.0f, 16.0f, 16.0f, 16.0f};
  EXPECT_FLOAT_EQ(gaussianPixel(image.data(), 3, 3, 1, 1).r, 4.0f);
  EXPECT_FLOAT_EQ(gaussianPixel(image.data(), 3, 3, 1, 0).g, 2.0f);
  EXPECT_FLOAT_EQ(gaussianPixel(image.data(), 3, 3, 0, 0).b, 1.0f);
  EXPECT_FLOAT_EQ(gaussianPixel(image.data(), 3, 3, 2, 2).a, 1.0f);
}

TEST(Gaussian, KeepsAConstantImageConstantAtTheEdges) {
  std::vector<Rgba> image(12, Rgba{0.3f, 0.6f, 0.9f, 1.0f});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const Rgba p = gaussianPixel(image.data(), 4, 3, x, y);
      EXPECT_FLOAT_EQ(p.r, 0.3f);
      EXPECT_FLOAT_EQ(p.a, 1.0f);
    }
}

}  // namespace
}  // namespace pbvr::detail
