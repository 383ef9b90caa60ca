#include "xml_appended.hpp"

#include <cstdint>
#include <fstream>
#include <optional>
#include <string_view>
#include <vector>

namespace pbvr::vtk::detail {
namespace {

// The value of attribute `name` in the tag that starts at `tag`, if any.
std::optional<std::string> attribute(std::string_view text, std::size_t tag,
                                     std::string_view name) {
  const std::size_t end = text.find('>', tag);
  const std::string key = " " + std::string(name) + "=\"";
  const std::size_t at = text.find(key, tag);
  if (at == std::string_view::npos || at > end) return std::nullopt;
  const std::size_t start = at + key.size(), close = text.find('"', start);
  if (close == std::string_view::npos || close > end) return std::nullopt;
  return std::string(text.substr(start, close - start));
}

class HeaderReader {
 public:
  HeaderReader(std::ifstream& file, std::uint64_t fileSize, int bytes, bool bigEndian)
      : file_(file), fileSize_(fileSize), bytes_(bytes), bigEndian_(bigEndian) {}
  // The unsigned integer at `position`; nullopt past the end of the file.
  std::optional<std::uint64_t> at(std::uint64_t position) {
    if (position + static_cast<std::uint64_t>(bytes_) > fileSize_) return std::nullopt;
    unsigned char b[8] = {};
    file_.clear();
    file_.seekg(static_cast<std::streamoff>(position));
    if (!file_.read(reinterpret_cast<char*>(b), bytes_)) return std::nullopt;
    std::uint64_t value = 0;
    for (int i = 0; i < bytes_; ++i)
      value |= std::uint64_t{b[bigEndian_ ? bytes_ - 1 - i : i]} << (8 * i);
    return value;
  }
  int bytes() const { return bytes_; }

 private:
  std::ifstream& file_;
  std::uint64_t fileSize_;
  int bytes_;
  bool bigEndian_;
};

std::string checkArray(HeaderReader& read, std::uint64_t start, std::uint64_t fileSize,
                       bool compressed, const std::string& offset) {
  const std::string where = "the appended array at offset " + offset + " ";
  const auto h = static_cast<std::uint64_t>(read.bytes());
  if (!compressed) {
    const std::optional<std::uint64_t> size = read.at(start);
    if (!size || *size > fileSize - start - h) return where + "runs past the end of the file";
    return {};
  }
  // nblocks, block size, last block's size, then each block's compressed size.
  const std::optional<std::uint64_t> blocks = read.at(start), blockSize = read.at(start + h),
                                     last = read.at(start + 2 * h);
  if (!blocks || !blockSize || !last) return where + "has its block table past the end of the file";
  if (*blocks == 0) return {};
  if (*blockSize == 0 || *last > *blockSize)
    return where + "has a block size of " + std::to_string(*blockSize) + " and a last block of " +
           std::to_string(*last);
  if (*blocks > (fileSize - start) / h) return where + "has more blocks than the file has bytes";
  std::uint64_t compressedBytes = 0;
  for (std::uint64_t b = 0; b < *blocks; ++b) {
    const std::optional<std::uint64_t> size = read.at(start + (3 + b) * h);
    if (!size) return where + "has its block table past the end of the file";
    compressedBytes += *size;
    if (compressedBytes > fileSize) return where + "has blocks past the end of the file";
  }
  return {};
}

}  // namespace

std::string checkXmlAppended(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return {};
  const auto fileSize = static_cast<std::uint64_t>(file.tellg());
  file.seekg(0);
  // The XML before the appended data: read until "<AppendedData" (it comes
  // last), a megabyte at a time.
  std::string text, chunk(1 << 20, '\0');
  std::size_t appended = std::string::npos;
  while (appended == std::string::npos && file.read(chunk.data(), chunk.size()).gcount() > 0) {
    text.append(chunk.data(), static_cast<std::size_t>(file.gcount()));
    appended = text.find("<AppendedData");
  }
  if (appended == std::string::npos) return {};
  if (attribute(text, appended, "encoding").value_or("") != "raw") return {};
  const std::size_t underscore = text.find('_', appended);
  if (underscore == std::string::npos) return {};
  const std::uint64_t base = underscore + 1;
  const std::size_t root = text.find("<VTKFile");
  if (root == std::string::npos) return {};
  const bool compressed = attribute(text, root, "compressor").has_value();
  const bool bigEndian = attribute(text, root, "byte_order").value_or("") == "BigEndian";
  const int bytes = attribute(text, root, "header_type").value_or("UInt32") == "UInt64" ? 8 : 4;
  file.clear();
  HeaderReader read(file, fileSize, bytes, bigEndian);
  for (std::size_t tag = text.find("<DataArray"); tag < appended;
       tag = text.find("<DataArray", tag + 1)) {
    if (attribute(text, tag, "format").value_or("") != "appended") continue;
    const std::optional<std::string> offset = attribute(text, tag, "offset");
    std::uint64_t value = 0;
    if (!offset || offset->empty() || offset->size() > 19 ||
        offset->find_first_not_of("0123456789") != std::string::npos)
      return "an appended array without a valid offset";
    value = std::stoull(*offset);
    if (value > fileSize - base)
      return "the appended array at offset " + *offset + " starts past the end of the file";
    if (std::string problem = checkArray(read, base + value, fileSize, compressed, *offset);
        !problem.empty())
      return problem;
  }
  return {};
}

}  // namespace pbvr::vtk::detail
