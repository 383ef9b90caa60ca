// The PNG writer is checked against zlib (crc32, uncompress, which also checks
// the Adler-32) and against a row unfilter written here from the PNG
// specification, independent of the filters under test.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "io/png_row_filter.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Chunk {
  std::string type;
  Bytes data;
  std::uint32_t crc = 0;
};

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// Splits a PNG after its signature into chunks, checking the framing.
std::vector<Chunk> chunksOf(const Bytes& png) {
  std::vector<Chunk> chunks;
  std::size_t offset = 8;
  while (offset < png.size()) {
    EXPECT_LE(offset + 12, png.size());
    if (offset + 12 > png.size()) break;
    const std::uint32_t length = bigEndian32(&png[offset]);
    EXPECT_LE(offset + 12 + length, png.size());
    if (offset + 12 + length > png.size()) break;
    Chunk chunk;
    chunk.type.assign(png.begin() + offset + 4, png.begin() + offset + 8);
    chunk.data.assign(png.begin() + offset + 8, png.begin() + offset + 8 + length);
    chunk.crc = bigEndian32(&png[offset + 8 + length]);
    chunks.push_back(std::move(chunk));
    offset += 12 + length;
  }
  return chunks;
}

std::uint32_t zlibCrc(const Chunk& chunk) {
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(chunk.type.data()), 4);
  // crc32(crc, nullptr, 0) returns zlib's initial value, not crc: IEND is empty.
  if (!chunk.data.empty())
    crc = crc32(crc, chunk.data.data(), static_cast<uInt>(chunk.data.size()));
  return static_cast<std::uint32_t>(crc);
}

Bytes idatStream(const std::vector<Chunk>& chunks) {
  Bytes z;
  for (const Chunk& chunk : chunks) {
    if (chunk.type == "IDAT") z.insert(z.end(), chunk.data.begin(), chunk.data.end());
  }
  return z;
}

Bytes inflate(const Bytes& z, std::size_t expectedSize) {
  Bytes raw(expectedSize + 1);  // one spare byte: a longer stream must not fit
  uLongf size = static_cast<uLongf>(raw.size());
  EXPECT_EQ(uncompress(raw.data(), &size, z.data(), static_cast<uLong>(z.size())), Z_OK);
  raw.resize(size);
  return raw;
}

// Undoes one filtered row in place (PNG specification, section 9.2), given
// the unfiltered row above (zeros above the first row).
void unfilterRow(std::uint8_t filter, std::uint8_t* row, const std::uint8_t* prior,
                 std::size_t size) {
  constexpr std::size_t bpp = 4;
  for (std::size_t i = 0; i < size; ++i) {
    const int left = i >= bpp ? row[i - bpp] : 0;
    const int up = prior[i];
    const int upperLeft = i >= bpp ? prior[i - bpp] : 0;
    int prediction = 0;
    switch (filter) {
      case 0:
        break;
      case 1:
        prediction = left;
        break;
      case 2:
        prediction = up;
        break;
      case 3:
        prediction = (left + up) / 2;
        break;
      case 4: {
        const int p = left + up - upperLeft;
        const int pa = std::abs(p - left), pb = std::abs(p - up), pc = std::abs(p - upperLeft);
        prediction = (pa <= pb && pa <= pc) ? left : (pb <= pc ? up : upperLeft);
        break;
      }
      default:
        ADD_FAILURE() << "filter type " << int{filter};
    }
    row[i] = static_cast<std::uint8_t>(row[i] + prediction);
  }
}

struct Decoded {
  Bytes pixels;                       // RGBA bytes, row after row
  std::vector<std::uint8_t> filters;  // the filter byte of each row
};

// Inflates the IDAT stream and unfilters every scanline.
Decoded decodePixels(const Bytes& png, int width, int height) {
  const std::size_t rowBytes = 4 * static_cast<std::size_t>(width);
  const Bytes raw =
      inflate(idatStream(chunksOf(png)), (rowBytes + 1) * static_cast<std::size_t>(height));
  Decoded decoded;
  EXPECT_EQ(raw.size(), (rowBytes + 1) * static_cast<std::size_t>(height));
  if (raw.size() != (rowBytes + 1) * static_cast<std::size_t>(height)) return decoded;
  Bytes prior(rowBytes, 0);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* line = &raw[static_cast<std::size_t>(y) * (rowBytes + 1)];
    Bytes row(line + 1, line + 1 + rowBytes);
    unfilterRow(line[0], row.data(), prior.data(), rowBytes);
    decoded.filters.push_back(line[0]);
    decoded.pixels.insert(decoded.pixels.end(), row.begin(), row.end());
    prior = row;
  }
  return decoded;
}

// RGBA bytes, per row: what the decoder must get back.
Bytes expectedPixelBytes(const pbvr::Image& image, std::uint8_t (*toByte)(float)) {
  Bytes raw;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const pbvr::Rgba& c = image.at(x, y);
      raw.insert(raw.end(), {toByte(c.r), toByte(c.g), toByte(c.b), toByte(c.a)});
    }
  }
  return raw;
}

// The size the former writer's stored (uncompressed) deflate blocks made.
std::size_t storedPngSize(int width, int height) {
  const std::size_t raw = (4 * static_cast<std::size_t>(width) + 1) * height;
  const std::size_t zlib = 2 + raw + 5 * ((raw + 65534) / 65535) + 4;
  return 8 + (12 + 13) + (12 + zlib) + 12;
}

std::uint8_t patternByte(float v) {
  return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

// Every value is an exact multiple of 1/255, so the expected byte is plain.
pbvr::Image patternImage(int width, int height) {
  pbvr::Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.at(x, y) = {static_cast<float>(x % 256) / 255.0f, static_cast<float>(y % 256) / 255.0f,
                        static_cast<float>((x * 7 + y * 3) % 256) / 255.0f, 1.0f};
    }
  }
  return image;
}

TEST(Png, SignatureAndHeader) {
  const Bytes png = pbvr::encodePng(pbvr::Image(3, 2));
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(Bytes(png.begin(), png.begin() + 8),
            (Bytes{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}));
  const std::vector<Chunk> chunks = chunksOf(png);
  ASSERT_GE(chunks.size(), 3u);
  EXPECT_EQ(chunks.front().type, "IHDR");
  const Bytes& ihdr = chunks.front().data;
  ASSERT_EQ(ihdr.size(), 13u);
  EXPECT_EQ(bigEndian32(&ihdr[0]), 3u);  // width
  EXPECT_EQ(bigEndian32(&ihdr[4]), 2u);  // height
  EXPECT_EQ(ihdr[8], 8);                 // bit depth
  EXPECT_EQ(ihdr[9], 6);                 // colour type RGBA
  EXPECT_EQ(ihdr[10], 0);                // compression
  EXPECT_EQ(ihdr[11], 0);                // filter method
  EXPECT_EQ(ihdr[12], 0);                // no interlace
  EXPECT_EQ(chunks.back().type, "IEND");
  EXPECT_TRUE(chunks.back().data.empty());
  EXPECT_EQ(chunks.back().crc, 0xae426082u);  // the CRC every PNG's IEND has
  for (std::size_t i = 1; i + 1 < chunks.size(); ++i) EXPECT_EQ(chunks[i].type, "IDAT");
}

TEST(Png, EveryChunkCrcMatchesZlib) {
  const Bytes png = pbvr::encodePng(patternImage(40, 30));
  const std::vector<Chunk> chunks = chunksOf(png);
  ASSERT_EQ(chunks.size(), 3u);
  for (const Chunk& chunk : chunks) EXPECT_EQ(chunk.crc, zlibCrc(chunk)) << chunk.type;
}

TEST(Png, PixelsAreClampedRoundedAndNanIsZero) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  pbvr::Image image(3, 2);
  image.at(0, 0) = {0.0f, 1.0f, 0.5f, 0.25f};            // 0, 255, 128 (127.5 rounds up), 64
  image.at(1, 0) = {-1.0f, 2.0f, nan, inf};              // 0, 255, 0, 255
  image.at(2, 0) = {1.0f / 255.0f, 0.2f, 0.998f, -inf};  // 1, 51, 254, 0
  image.at(0, 1) = {0.501f, 0.499f, 0.0019f, 0.0021f};   // 128, 127, 0, 1
  image.at(1, 1) = {-0.0f, 1.0001f, 0.75f, 0.1f};        // 0, 255, 191, 26
  image.at(2, 1) = {1e-30f, 0.9999f, nan, 0.6f};         // 0, 255, 0, 153
  const Bytes expected = {0,   255, 128, 64, 0, 255, 0,   255, 1, 51,  254, 0,
                          128, 127, 0,   1,  0, 255, 191, 26,  0, 255, 0,   153};
  EXPECT_EQ(decodePixels(pbvr::encodePng(image), 3, 2).pixels, expected);
}

// 600 x 400: 960,400 scanline bytes, deflated in several bands that must
// join into one stream with one Adler-32.
TEST(Png, LargeImagesRoundTripThroughOneZlibStream) {
  const pbvr::Image image = patternImage(600, 400);
  const Bytes png = pbvr::encodePng(image);
  const Bytes z = idatStream(chunksOf(png));
  ASSERT_GE(z.size(), 6u);
  EXPECT_EQ((z[0] * 256 + z[1]) % 31, 0);
  EXPECT_EQ(z[0] & 0x0f, 8);  // deflate
  // uncompress checks the stream's Adler-32 against what it inflated.
  EXPECT_EQ(decodePixels(png, 600, 400).pixels, expectedPixelBytes(image, patternByte));
}

// Random rows of 1, 2, 3 and 7 pixels through every filter and back.
TEST(Png, EveryRowFilterRoundTripsExactly) {
  std::mt19937 random(15);
  std::uniform_int_distribution<int> byte(0, 255);
  for (const std::size_t pixels : {1u, 2u, 3u, 7u}) {
    const std::size_t size = 4 * pixels;
    for (int trial = 0; trial < 50; ++trial) {
      Bytes row(size), prior(size);
      for (std::uint8_t& b : row) b = static_cast<std::uint8_t>(byte(random));
      for (std::uint8_t& b : prior) b = static_cast<std::uint8_t>(byte(random));
      for (int type = 0; type < pbvr::detail::kPngRowFilterCount; ++type) {
        Bytes filtered(size);
        pbvr::detail::filterPngRow(static_cast<pbvr::detail::PngRowFilter>(type), row.data(),
                                   prior.data(), size, filtered.data());
        unfilterRow(static_cast<std::uint8_t>(type), filtered.data(), prior.data(), size);
        EXPECT_EQ(filtered, row) << "filter " << type << ", " << pixels << " pixels";
      }
    }
  }
}

TEST(Png, AdaptiveChoiceHasTheSmallestSignedSum) {
  std::mt19937 random(16);
  std::uniform_int_distribution<int> step(-3, 3);
  const std::size_t size = 4 * 33;
  Bytes prior(size), row(size);
  for (int trial = 0; trial < 40; ++trial) {
    // Gradients with small noise, the kind of row a render has.
    for (std::size_t i = 0; i < size; ++i)
      row[i] = static_cast<std::uint8_t>(prior[i] + (i / 4) * (trial % 5) + step(random));
    Bytes out(size), scratch(size);
    const pbvr::detail::PngRowFilter chosen = pbvr::detail::filterPngRowAdaptively(
        row.data(), prior.data(), size, out.data(), scratch.data());
    auto signedSum = [](const Bytes& bytes) {
      long sum = 0;
      for (const std::uint8_t b : bytes) sum += b < 128 ? b : 256 - b;
      return sum;
    };
    Bytes expected(size);
    pbvr::detail::filterPngRow(chosen, row.data(), prior.data(), size, expected.data());
    EXPECT_EQ(out, expected);
    for (int type = 0; type < pbvr::detail::kPngRowFilterCount; ++type) {
      Bytes other(size);
      pbvr::detail::filterPngRow(static_cast<pbvr::detail::PngRowFilter>(type), row.data(),
                                 prior.data(), size, other.data());
      EXPECT_LE(signedSum(out), signedSum(other)) << "filter " << type;
    }
    prior = row;
  }
}

pbvr::Image imageOfBytes(int width, int height, const Bytes& bytes) {
  pbvr::Image image(width, height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = {bytes[4 * i] / 255.0f, bytes[4 * i + 1] / 255.0f, bytes[4 * i + 2] / 255.0f,
                       bytes[4 * i + 3] / 255.0f};
  }
  return image;
}

// Each row is made so that one filter predicts it best (exactly, but for
// Paeth's first pixel), so the adaptive choice picks each of the five.
TEST(Png, EachFilterIsChosenWhereItFits) {
  const int width = 9;
  const std::size_t rowBytes = 4 * width;
  // mt19937's raw output is the same in every standard library (a
  // distribution's is not), so the rows, and the choices, are fixed.
  std::mt19937 random(17);
  auto randomRow = [&] {
    Bytes row(rowBytes);
    for (std::uint8_t& b : row) b = static_cast<std::uint8_t>(random() >> 24);
    return row;
  };
  std::vector<Bytes> rows;
  rows.push_back(Bytes(rowBytes, 0));  // None: already zeros
  rows.push_back(randomRow());         // (noise, to predict from)
  rows.push_back(rows.back());         // Up: the row above again
  Bytes sub(rowBytes);
  for (std::size_t i = 0; i < rowBytes; ++i) sub[i] = static_cast<std::uint8_t>(37 * (i % 4) + 5);
  rows.push_back(sub);  // Sub: one colour across the row
  rows.push_back(randomRow());
  Bytes average(rowBytes);
  {
    const Bytes& up = rows.back();
    for (std::size_t i = 0; i < rowBytes; ++i)
      average[i] = static_cast<std::uint8_t>(((i >= 4 ? average[i - 4] : 0) + up[i]) / 2);
  }
  rows.push_back(average);  // Average of left and up
  // Paeth: under a flat row it predicts from the left (as Sub does), and
  // from the row above for the first pixel (as Up does), so it alone leaves
  // nothing but the first pixel's small difference.
  rows.push_back(Bytes(rowBytes, 50));
  rows.push_back(Bytes(rowBytes, 60));
  const std::vector<std::pair<std::size_t, int>> expected = {
      {0, 0}, {2, 2}, {3, 1}, {5, 3}, {7, 4}};  // (row, filter type)
  for (const auto& [y, type] : expected) {
    const Bytes& prior = y == 0 ? Bytes(rowBytes, 0) : rows[y - 1];
    Bytes out(rowBytes), scratch(rowBytes);
    const auto chosen = pbvr::detail::filterPngRowAdaptively(rows[y].data(), prior.data(), rowBytes,
                                                             out.data(), scratch.data());
    EXPECT_EQ(static_cast<int>(chosen), type) << "row " << y;
    unfilterRow(static_cast<std::uint8_t>(chosen), out.data(), prior.data(), rowBytes);
    EXPECT_EQ(out, rows[y]) << "row " << y;
  }
}

// The encoder filters where a sample says it pays: a smooth image is
// filtered (Sub and Up predict a gradient nearly exactly) and comes back exact.
TEST(Png, SmoothImagesAreFilteredAndRoundTrip) {
  const int width = 96, height = 80;
  Bytes bytes(4 * static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const std::size_t pixel = i / 4, x = pixel % width, y = pixel / width;
    bytes[i] = static_cast<std::uint8_t>((x * (i % 4 + 1) + y * 2 + (x * y) / 64) & 0xff);
  }
  const Decoded decoded =
      decodePixels(pbvr::encodePng(imageOfBytes(width, height, bytes)), width, height);
  EXPECT_EQ(decoded.pixels, bytes);
  EXPECT_NE(std::count(decoded.filters.begin(), decoded.filters.end(), 0),
            static_cast<std::ptrdiff_t>(decoded.filters.size()));
}

// Single pixels, rows and columns and odd sizes, of noise and of gradients.
TEST(Png, EdgeAndOddSizesRoundTripExactly) {
  std::mt19937 random(18);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<std::pair<int, int>> sizes = {{1, 1}, {1, 9},   {11, 1}, {2, 3},
                                                  {7, 5}, {13, 11}, {31, 17}};
  for (const auto& [width, height] : sizes) {
    const std::size_t count = 4 * static_cast<std::size_t>(width) * height;
    Bytes noise(count), gradient(count);
    for (std::size_t i = 0; i < count; ++i) {
      noise[i] = static_cast<std::uint8_t>(byte(random));
      const std::size_t pixel = i / 4;
      gradient[i] = static_cast<std::uint8_t>(3 * (pixel % width) + 5 * (pixel / width) + i % 4);
    }
    for (const Bytes* bytes : {&noise, &gradient}) {
      const Decoded decoded =
          decodePixels(pbvr::encodePng(imageOfBytes(width, height, *bytes)), width, height);
      EXPECT_EQ(decoded.pixels, *bytes) << width << " x " << height;
    }
  }
}

// A small frame of a real render: it must come out exactly, and at a
// fraction of what stored blocks took.
TEST(Png, ARenderedFrameIsExactAndSmallerThanStoredBlocks) {
  const pbvr::TetMesh mesh = pbvr::makeGradedBoxMesh({.cubesPerAxis = 8});
  const pbvr::Scene scene(mesh.view(), "radial");
  pbvr::RenderSettings settings;
  settings.width = 240;
  settings.height = 160;
  settings.particleBudget = 200000;
  pbvr::Renderer renderer(pbvr::BackendKind::Cpu);
  pbvr::Image image = renderer
                          .render(scene, pbvr::TransferFunction::preset("rainbow", 0.5f),
                                  pbvr::Camera::frame(scene.bounds(), 1.5), settings)
                          .image;
  for (pbvr::Rgba& pixel : image.pixels) pixel.a = 1.0f;  // as pbvr-render writes it
  const Bytes png = pbvr::encodePng(image);
  auto toByte = [](float v) -> std::uint8_t {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lround(static_cast<double>(v) * 255.0));
  };
  EXPECT_EQ(decodePixels(png, 240, 160).pixels, expectedPixelBytes(image, +toByte));
  EXPECT_LT(png.size(), storedPngSize(240, 160) / 3)
      << png.size() << " bytes against " << storedPngSize(240, 160) << " stored";
}

TEST(Png, RejectsEmptyAndInconsistentImages) {
  EXPECT_THROW(pbvr::encodePng(pbvr::Image()), pbvr::InvalidArgumentError);
  EXPECT_THROW(pbvr::encodePng(pbvr::Image(0, 5)), pbvr::InvalidArgumentError);
  pbvr::Image negative;
  negative.width = -2;
  negative.height = 3;
  EXPECT_THROW(pbvr::encodePng(negative), pbvr::InvalidArgumentError);
  pbvr::Image inconsistent(4, 4);
  inconsistent.pixels.pop_back();
  EXPECT_THROW(pbvr::encodePng(inconsistent), pbvr::InvalidArgumentError);
  EXPECT_THROW(pbvr::writePng(testing::TempDir() + "pbvr-test-empty.png", pbvr::Image()),
               pbvr::InvalidArgumentError);
}

TEST(Png, WritePngWritesTheEncodedBytes) {
  const pbvr::Image image = patternImage(17, 9);
  const std::string path = testing::TempDir() + "pbvr-test-png-write.png";
  pbvr::writePng(path, image);
  std::ifstream in(path, std::ios::binary);
  const Bytes file{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(file, pbvr::encodePng(image));
  std::filesystem::remove(path);
}

TEST(Png, UnwritablePathThrowsFileErrorNamingIt) {
  const std::string path = "/nonexistent-pbvr-dir/image.png";
  try {
    pbvr::writePng(path, pbvr::Image(2, 2));
    FAIL() << "no exception";
  } catch (const pbvr::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
  }
}

}  // namespace
