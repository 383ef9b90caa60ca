// Image error metrics and the PFM format.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/image_metrics.hpp"

namespace pbvr {
namespace {

TEST(ImageMetrics, KnownDifferences) {
  Image a(2, 1), b(2, 1);
  a.pixels = {{0.5f, 0.5f, 0.5f, 1.0f}, {0.0f, 0.0f, 0.0f, 0.0f}};
  b.pixels = {{0.5f, 0.5f, 0.5f, 0.0f}, {0.0f, 0.0f, 0.3f, 1.0f}};  // alpha is not compared
  const ImageError e = compareImages(a, b);
  EXPECT_NEAR(e.rmse, 0.3 / std::sqrt(6.0), 1e-7);
  EXPECT_NEAR(e.maxAbs, 0.3, 1e-7);
  EXPECT_NEAR(e.bias, -0.3 / 6.0, 1e-7);
  EXPECT_NEAR(e.psnr, 10.0 * std::log10(6.0 / 0.09), 1e-5);
  EXPECT_TRUE(std::isinf(compareImages(a, a).psnr));
  EXPECT_THROW(compareImages(a, Image(1, 2)), InvalidArgumentError);
  EXPECT_THROW(compareImages(Image(), Image()), InvalidArgumentError);
}

TEST(Pfm, RoundTripIsLossless) {
  Image image(3, 2);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = {0.1f * i, 1.0f / (i + 3.0f), -0.25f, 1.0f};
  const auto path = std::filesystem::temp_directory_path() / "pbvr_roundtrip.pfm";
  writePfm(path.string(), image);
  const Image back = readPfm(path.string());
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, image.pixels);
  std::filesystem::remove(path);
}

TEST(Pfm, BadFilesAreClearErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_THROW(readPfm((dir / "pbvr_missing.pfm").string()), FileError);
  const auto truncated = dir / "pbvr_truncated.pfm";
  std::ofstream(truncated, std::ios::binary) << "PF\n4 4\n-1.0\n" << std::string(20, '\0');
  EXPECT_THROW(readPfm(truncated.string()), FileError);
  const auto wrong = dir / "pbvr_wrong.pfm";
  std::ofstream(wrong, std::ios::binary) << "P6\n4 4\n255\n";
  EXPECT_THROW(readPfm(wrong.string()), FileError);
  std::filesystem::remove(truncated);
  std::filesystem::remove(wrong);
  EXPECT_THROW(writePfm((dir / "no_such_dir" / "x.pfm").string(), Image(1, 1)), FileError);
}

}  // namespace
}  // namespace pbvr
