// pbvr_check_image FILE WIDTH HEIGHT [R,G,B]: checks an image a CLI test wrote.
// pbvr_check_image --crop PART WHOLE X Y: checks that PART is, value for
// value, the crop of WHOLE at (X, Y) of PART's size (a display wall's tile
// against the whole wall rendered at once).
//
// Passes (exit 0) when FILE is a PNG (8-bit RGB or RGBA, any filters) or a PFM
// (colour, either byte order) of WIDTH x HEIGHT with at least one pixel unlike
// the background R,G,B (0..1, default 0,0,0): a render that wrote only the
// background drew nothing. Decodes on its own (zlib for PNG's IDAT), so the
// check does not trust the library's writers. Prints the size and the count
// of pixels off the background either way.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Decoded {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3, in 0..1
};

Bytes readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot open " + path);
  return Bytes(std::istreambuf_iterator<char>(file), {});
}

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

Decoded decodePng(const Bytes& file) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (file.size() < 8 || !std::equal(kSignature, kSignature + 8, file.begin()))
    throw std::runtime_error("not a PNG (signature)");
  Decoded image;
  int channels = 0;
  Bytes idat;
  for (std::size_t at = 8; at + 12 <= file.size();) {
    const std::uint32_t length = bigEndian32(&file[at]);
    const std::string type(file.begin() + at + 4, file.begin() + at + 8);
    if (at + 12 + length > file.size()) throw std::runtime_error("truncated chunk " + type);
    const std::uint8_t* data = &file[at + 8];
    if (type == "IHDR") {
      image.width = static_cast<int>(bigEndian32(data));
      image.height = static_cast<int>(bigEndian32(data + 4));
      const int depth = data[8], colour = data[9], interlace = data[12];
      if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0)
        throw std::runtime_error("PNG is not 8-bit RGB/RGBA without interlace");
      channels = colour == 6 ? 4 : 3;
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + length);
    }
    at += 12 + length;
  }
  if (channels == 0) throw std::runtime_error("PNG has no IHDR");
  const std::size_t stride = static_cast<std::size_t>(image.width) * channels;
  Bytes raw((stride + 1) * image.height);
  uLongf rawSize = raw.size();
  if (uncompress(raw.data(), &rawSize, idat.data(), idat.size()) != Z_OK || rawSize != raw.size())
    throw std::runtime_error("IDAT does not inflate to the image's scanlines");
  Bytes previous(stride, 0), row(stride);
  image.rgb.reserve(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* line = &raw[y * (stride + 1)];
    const int filter = line[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? row[i - channels] : 0;
      const int b = previous[i];
      const int c = i >= static_cast<std::size_t>(channels) ? previous[i - channels] : 0;
      const int predictor = filter == 0   ? 0
                            : filter == 1 ? a
                            : filter == 2 ? b
                            : filter == 3 ? (a + b) / 2
                            : filter == 4 ? paeth(a, b, c)
                                          : -1;
      if (predictor < 0) throw std::runtime_error("bad PNG filter " + std::to_string(filter));
      row[i] = static_cast<std::uint8_t>(line[1 + i] + predictor);
    }
    for (int x = 0; x < image.width; ++x)
      for (int k = 0; k < 3; ++k) image.rgb.push_back(row[x * channels + k] / 255.0f);
    previous = row;
  }
  return image;
}

Decoded decodePfm(const Bytes& file) {
  std::istringstream header(
      std::string(file.begin(), file.begin() + std::min<std::size_t>(file.size(), 256)));
  std::string magic;
  double scale = 0.0;
  Decoded image;
  header >> magic >> image.width >> image.height >> scale;
  if (magic != "PF" || !header) throw std::runtime_error("not a colour PFM");
  const std::size_t start = static_cast<std::size_t>(header.tellg()) + 1;  // one whitespace byte
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height * 3;
  if (file.size() != start + count * 4) throw std::runtime_error("PFM size does not match");
  const bool bigEndian = scale > 0.0;
  image.rgb.resize(count);
  // PFM stores the bottom row first; Decoded's rows run from the top, as PNG's.
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint8_t b[4];
    for (int k = 0; k < 4; ++k) b[k] = file[start + i * 4 + (bigEndian ? 3 - k : k)];
    const std::size_t y = i / row, flipped = (image.height - 1 - y) * row + i % row;
    std::memcpy(&image.rgb[flipped], b, 4);
  }
  return image;
}

}  // namespace

int checkCrop(const std::string& partPath, const std::string& wholePath, int x0, int y0) {
  const auto decode = [](const std::string& path) {
    const Bytes file = readFile(path);
    const bool pfm = path.size() >= 4 && path.compare(path.size() - 4, 4, ".pfm") == 0;
    return pfm ? decodePfm(file) : decodePng(file);
  };
  const Decoded part = decode(partPath), whole = decode(wholePath);
  if (x0 < 0 || y0 < 0 || x0 + part.width > whole.width || y0 + part.height > whole.height) {
    std::cerr << partPath << " (" << part.width << "x" << part.height << ") at " << x0 << "," << y0
              << " is not inside " << wholePath << " (" << whole.width << "x" << whole.height
              << ")\n";
    return 1;
  }
  std::size_t differ = 0;
  for (int y = 0; y < part.height; ++y)
    for (int x = 0; x < part.width; ++x)
      for (int k = 0; k < 3; ++k)
        differ +=
            part.rgb[3 * (static_cast<std::size_t>(y) * part.width + x) + k] !=
                    whole.rgb[3 * (static_cast<std::size_t>(y + y0) * whole.width + x + x0) + k]
                ? 1
                : 0;
  std::cout << partPath << ": " << differ << " of " << part.rgb.size() << " values differ from "
            << wholePath << " at " << x0 << "," << y0 << '\n';
  return differ == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "--crop") {
    try {
      return checkCrop(argv[2], argv[3], std::stoi(argv[4]), std::stoi(argv[5]));
    } catch (const std::exception& error) {
      std::cerr << argv[2] << ": " << error.what() << '\n';
      return 1;
    }
  }
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: pbvr_check_image FILE WIDTH HEIGHT [R,G,B]\n"
                 "       pbvr_check_image --crop PART WHOLE X Y\n";
    return 2;
  }
  try {
    const std::string path = argv[1];
    const int width = std::stoi(argv[2]), height = std::stoi(argv[3]);
    float background[3] = {0.0f, 0.0f, 0.0f};
    if (argc == 5 &&
        std::sscanf(argv[4], "%f,%f,%f", &background[0], &background[1], &background[2]) != 3)
      throw std::runtime_error("bad background " + std::string(argv[4]));
    const Bytes file = readFile(path);
    const bool pfm = path.size() >= 4 && path.compare(path.size() - 4, 4, ".pfm") == 0;
    const Decoded image = pfm ? decodePfm(file) : decodePng(file);
    // Half an 8-bit step: a PNG's background rounds to within it.
    constexpr float kTolerance = 0.5f / 255.0f;
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
      bool same = true;
      for (int k = 0; k < 3; ++k)
        same = same && std::abs(image.rgb[i + k] - background[k]) <= kTolerance;
      drawn += same ? 0 : 1;
    }
    std::cout << path << ": " << image.width << "x" << image.height << ", " << drawn
              << " pixels off the background\n";
    if (image.width != width || image.height != height) {
      std::cerr << "expected " << width << "x" << height << '\n';
      return 1;
    }
    if (drawn == 0) {
      std::cerr << "every pixel is the background\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& error) {
    std::cerr << argv[1] << ": " << error.what() << '\n';
    return 1;
  }
}
