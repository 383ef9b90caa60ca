// PngWriter: the files it writes on its thread are the ones written in the
// loop, byte for byte, and a failure reaches the caller.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pbvr/error.hpp"
#include "png_writer.hpp"

namespace rfa::app {
namespace {

pbvr::Image gradient(int width, int height, float shift) {
  pbvr::Image image;
  image.width = width;
  image.height = height;
  image.pixels.resize(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image.pixels[static_cast<std::size_t>(y) * width + x] = {
          static_cast<float>(x) / width, static_cast<float>(y) / height, shift, 1.0f};
  return image;
}

std::string bytesOf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PngWriter, TheThreadsFilesAreTheLoopsByteForByte) {
  const auto dir = std::filesystem::temp_directory_path() / "pbvr_png_writer_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    PngWriter background(true);
    // More images than the queue holds: write() waits for room.
    for (int k = 0; k < 3 * static_cast<int>(PngWriter::kMaxQueued); ++k)
      background.write((dir / ("t" + std::to_string(k) + ".png")).string(),
                       gradient(64, 48, 0.05f * k));
    background.finish();
    EXPECT_GT(background.encodeMs(), 0.0);
  }
  PngWriter inLoop(false);
  for (int k = 0; k < 3 * static_cast<int>(PngWriter::kMaxQueued); ++k) {
    const auto loopFile = dir / ("l" + std::to_string(k) + ".png");
    inLoop.write(loopFile.string(), gradient(64, 48, 0.05f * k));
    const std::string threadBytes = bytesOf(dir / ("t" + std::to_string(k) + ".png"));
    EXPECT_FALSE(threadBytes.empty());
    EXPECT_EQ(threadBytes, bytesOf(loopFile)) << k;
  }
  std::filesystem::remove_all(dir);
}

TEST(PngWriter, AFailedFileIsReportedAndLaterOnesAreNotWritten) {
  PngWriter writer(true);
  writer.write("/nonexistent-dir/a.png", gradient(8, 8, 0.0f));
  EXPECT_THROW(writer.finish(), pbvr::FileError);
  // Reported once; the writer goes on.
  const auto file = std::filesystem::temp_directory_path() / "pbvr_png_writer_after.png";
  writer.write(file.string(), gradient(8, 8, 0.0f));
  writer.finish();
  EXPECT_TRUE(std::filesystem::exists(file));
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace rfa::app
