// PNG writer: 8-bit RGBA scanlines deflated by zlib in bands on the CPU
// backend's threads, unfiltered or filtered as libpng does by default
// (png_row_filter.hpp), whichever a sample of the image says is smaller.
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "cpu/parallel_for.hpp"
#include "io/png_row_filter.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"

namespace pbvr {

std::uint8_t toByte(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::lround(static_cast<double>(v) * 255.0));
}

namespace {

using detail::kPngBytesPerPixel;
using detail::parallelFor;
using detail::resolveThreadCount;

constexpr std::array<std::uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kMaxChunkData = 0x7fffffff;  // PNG chunk lengths are < 2^31
// zlib's level 3. Deflating a 1200x800 spx.inp frame (unfiltered) on one
// thread takes 20 ms for 234 kB at level 1, 27 ms for 224 kB at 3 and 49 ms
// for 183 kB at 6, zlib's default; on two cores the frame renders in about
// 30 ms, and encoding has to stay below that.
constexpr int kDeflateLevel = 3;
// Rows are deflated in bands of about this many bytes, one band per task.
constexpr std::size_t kBandBytes = std::size_t{256} << 10;
// Output grows by at least this much per deflate call.
constexpr std::size_t kDeflateStep = std::size_t{1} << 16;

void appendBigEndian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

// `size` is at most kMaxChunkData, so it fits zlib's uInt.
void appendChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data,
                 std::size_t size) {
  appendBigEndian32(out, static_cast<std::uint32_t>(size));
  const std::size_t crcBegin = out.size();
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  const uLong crc =
      crc32(crc32(0L, Z_NULL, 0), out.data() + crcBegin, static_cast<uInt>(out.size() - crcBegin));
  appendBigEndian32(out, static_cast<std::uint32_t>(crc));
}

[[noreturn]] void throwZlibError(const char* call, int code, const z_stream& stream) {
  const std::string detail = stream.msg != nullptr ? stream.msg : "no message";
  if (code == Z_MEM_ERROR)
    throw OutOfMemoryError(std::string("PNG encoding: zlib's ") + call + " ran out of memory");
  throw Error(std::string("PNG encoding: zlib's ") + call + " failed with code " +
              std::to_string(code) + " (" + detail + ")");
}

// Raw deflate (RFC 1951) of one band of scanlines, fed piece by piece, with
// the Adler-32 of what went in. Bands deflated apart concatenate into one
// stream: every band but the last ends with a sync flush (byte-aligned, not
// final).
class Deflater {
 public:
  explicit Deflater(int level) {
    // -15: a 32 KiB window and no zlib header or trailer; the bands share one.
    const int code = deflateInit2(&stream_, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
    if (code != Z_OK) throwZlibError("deflateInit2", code, stream_);
  }
  ~Deflater() { deflateEnd(&stream_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void add(const std::uint8_t* data, std::size_t size) {
    // avail_in is 32 bits: a row of a very wide image goes in several pieces.
    while (size > 0) {
      const std::size_t piece = std::min<std::size_t>(size, std::numeric_limits<uInt>::max());
      adler_ = adler32(adler_, data, static_cast<uInt>(piece));
      stream_.next_in = const_cast<Bytef*>(data);  // zlib's API predates const; it only reads
      stream_.avail_in = static_cast<uInt>(piece);
      while (stream_.avail_in > 0) run(Z_NO_FLUSH);
      data += piece;
      size -= piece;
    }
  }

  /// Ends the band: the last one of the stream finishes it.
  void finish(bool last) {
    stream_.next_in = Z_NULL;
    stream_.avail_in = 0;
    if (last) {
      while (run(Z_FINISH) != Z_STREAM_END) {
      }
    } else {
      // Done when a call leaves output space unused: the flush is complete.
      do run(Z_SYNC_FLUSH);
      while (stream_.avail_out == 0);
    }
    out_.resize(used_);
  }

  const std::vector<std::uint8_t>& bytes() const { return out_; }
  /// The Adler-32 of the band's input, and its length, for adler32_combine.
  uLong adler() const { return adler_; }
  std::uint64_t inputBytes() const { return stream_.total_in; }

 private:
  int run(int flush) {
    const std::size_t step =
        std::min<std::size_t>(std::max(kDeflateStep, used_ / 2), std::numeric_limits<uInt>::max());
    out_.resize(used_ + step);
    stream_.next_out = out_.data() + used_;
    stream_.avail_out = static_cast<uInt>(step);
    const int code = deflate(&stream_, flush);
    // Z_BUF_ERROR only says that no progress was possible this call.
    if (code != Z_OK && code != Z_STREAM_END && code != Z_BUF_ERROR)
      throwZlibError("deflate", code, stream_);
    used_ += step - stream_.avail_out;
    return code;
  }

  z_stream stream_{};
  std::vector<std::uint8_t> out_;
  std::size_t used_ = 0;
  uLong adler_ = adler32(0L, Z_NULL, 0);
};

// Scanline bytes, one row at a time: filter byte, then RGBA.
class ScanlineWriter {
 public:
  explicit ScanlineWriter(std::size_t width)
      : rowBytes_(width * kPngBytesPerPixel),
        row_(rowBytes_),
        prior_(rowBytes_, 0),  // the row above the first is zeros
        line_(rowBytes_ + 1),
        scratch_(rowBytes_) {}

  /// The scanline of row y, filtered adaptively or not at all (filter byte 0).
  /// The rows must come in order, except after restart().
  const std::vector<std::uint8_t>& line(const Image& image, int y, bool filter) {
    row_.swap(prior_);
    toBytes(image, y, row_.data());
    if (filter) {
      line_[0] = static_cast<std::uint8_t>(detail::filterPngRowAdaptively(
          row_.data(), prior_.data(), rowBytes_, line_.data() + 1, scratch_.data()));
    } else {
      line_[0] = 0;
      std::copy(row_.begin(), row_.end(), line_.begin() + 1);
    }
    return line_;
  }

  /// The next line() is of row y, after any earlier row.
  void restart(const Image& image, int y) {
    if (y == 0)
      std::fill(row_.begin(), row_.end(), std::uint8_t{0});
    else
      toBytes(image, y - 1, row_.data());
  }

 private:
  void toBytes(const Image& image, int y, std::uint8_t* bytes) const {
    const Rgba* pixels = &image.pixels[static_cast<std::size_t>(y) * image.width];
    for (std::size_t x = 0; x < rowBytes_ / kPngBytesPerPixel; ++x, bytes += kPngBytesPerPixel) {
      bytes[0] = toByte(pixels[x].r);
      bytes[1] = toByte(pixels[x].g);
      bytes[2] = toByte(pixels[x].b);
      bytes[3] = toByte(pixels[x].a);
    }
  }

  std::size_t rowBytes_;
  std::vector<std::uint8_t> row_, prior_, line_, scratch_;
};

// Rows [begin, end) deflated as one band.
std::unique_ptr<Deflater> deflateBand(const Image& image, int begin, int end, bool filter,
                                      int level, bool last) {
  ScanlineWriter writer(static_cast<std::size_t>(image.width));
  writer.restart(image, begin);
  auto deflater = std::make_unique<Deflater>(level);
  for (int y = begin; y < end; ++y) {
    const std::vector<std::uint8_t>& line = writer.line(image, y, filter);
    deflater->add(line.data(), line.size());
  }
  deflater->finish(last);
  return deflater;
}

// Whether row filters make this image smaller. The noisy particle images pbvr
// renders compress best unfiltered (by 3-30% on spx.inp frames), smooth ones
// (the exact reference, many averaged frames) best filtered (by 20%); the
// per-row heuristics tried (libpng's sum of magnitudes, least entropy) cannot
// tell them apart. So a sample, bands of kSampleBand rows every kSampleStride
// (an eighth of the image), is deflated both ways at level 1.
bool filteringPays(const Image& image) {
  constexpr int kSampleBand = 8, kSampleStride = 64;
  const int bands = (image.height + kSampleStride - 1) / kSampleStride;
  std::atomic<std::uint64_t> unfiltered{0}, filtered{0};
  parallelFor(resolveThreadCount(0), 2 * std::int64_t{bands}, 1,
              [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t job = begin; job < end; ++job) {
                  const int first = static_cast<int>(job / 2) * kSampleStride;
                  const bool filter = job % 2 == 1;
                  const std::size_t size =
                      deflateBand(image, first, std::min(first + kSampleBand, image.height), filter,
                                  1, true)
                          ->bytes()
                          .size();
                  (filter ? filtered : unfiltered) += size;
                }
              });
  return filtered < unfiltered;
}

// The zlib stream (RFC 1950) of the scanlines. Bands of rows are deflated on
// the CPU backend's threads (pigz's approach: each band starts with an empty
// window, which costs about 1% in size), so encoding stays a fraction of the
// frame that a few cores render. Each row is converted to bytes, filtered and
// deflated before the next: the scanlines never exist whole.
std::vector<std::uint8_t> zlibScanlines(const Image& image) {
  const bool filter = filteringPays(image);
  const std::size_t lineBytes = kPngBytesPerPixel * static_cast<std::size_t>(image.width) + 1;
  const int bandRows =
      static_cast<int>(std::clamp<std::size_t>(kBandBytes / lineBytes, 1, image.height));
  const int bands = (image.height + bandRows - 1) / bandRows;
  std::vector<std::unique_ptr<Deflater>> deflated(static_cast<std::size_t>(bands));
  parallelFor(resolveThreadCount(0), bands, 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t band = begin; band < end; ++band) {
      const int first = static_cast<int>(band) * bandRows;
      deflated[band] = deflateBand(image, first, std::min(first + bandRows, image.height), filter,
                                   kDeflateLevel, band + 1 == bands);
    }
  });
  // CMF 0x78: deflate with a 32 KiB window; FLG 0x5e: "fast" level, no
  // dictionary, and CMF * 256 + FLG a multiple of 31.
  std::vector<std::uint8_t> z = {0x78, 0x5e};
  uLong adler = adler32(0L, Z_NULL, 0);
  for (const std::unique_ptr<Deflater>& band : deflated) {
    z.insert(z.end(), band->bytes().begin(), band->bytes().end());
    adler = adler32_combine(adler, band->adler(), static_cast<z_off_t>(band->inputBytes()));
  }
  appendBigEndian32(z, static_cast<std::uint32_t>(adler));
  return z;
}

std::vector<std::uint8_t> assemblePng(const Image& image) {
  const std::vector<std::uint8_t> z = zlibScanlines(image);
  std::vector<std::uint8_t> png(kSignature.begin(), kSignature.end());
  png.reserve(z.size() + 64 + 12 * (z.size() / kMaxChunkData + 1));
  std::vector<std::uint8_t> header;
  appendBigEndian32(header, static_cast<std::uint32_t>(image.width));
  appendBigEndian32(header, static_cast<std::uint32_t>(image.height));
  // Bit depth 8, colour type 6 (RGBA), deflate, adaptive filtering, no interlace.
  header.insert(header.end(), {8, 6, 0, 0, 0});
  appendChunk(png, "IHDR", header.data(), header.size());
  for (std::size_t offset = 0; offset < z.size(); offset += kMaxChunkData) {
    appendChunk(png, "IDAT", z.data() + offset, std::min(kMaxChunkData, z.size() - offset));
  }
  appendChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0) {
    throw InvalidArgumentError("cannot encode a PNG of " + std::to_string(image.width) + " x " +
                               std::to_string(image.height) + " pixels: both must be positive");
  }
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw InvalidArgumentError("image of " + std::to_string(image.width) + " x " +
                               std::to_string(image.height) + " pixels holds " +
                               std::to_string(image.pixels.size()) + " pixels");
  }
  try {
    return assemblePng(image);
  } catch (const std::bad_alloc&) {
    throw OutOfMemoryError("encoding a PNG of " + std::to_string(image.width) + " x " +
                           std::to_string(image.height) + " pixels: out of memory");
  }
}

void writePng(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> png = encodePng(image);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                       &std::fclose);
  if (!file) throw FileError("cannot write '" + path + "': " + std::strerror(errno));
  const bool written = std::fwrite(png.data(), 1, png.size(), file.get()) == png.size();
  // fclose flushes: its failure (a full disk) is a failed write too.
  const bool closed = std::fclose(file.release()) == 0;
  if (!written || !closed) throw FileError("cannot write '" + path + "': " + std::strerror(errno));
}

}  // namespace pbvr
