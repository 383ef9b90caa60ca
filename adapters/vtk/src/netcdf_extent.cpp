// The header layout is the "NetCDF Classic and 64-bit Offset Format" and the
// CDF-5 specification: big-endian, 4-byte aligned, counts and sizes 4 bytes
// wide (8 in CDF-5), data offsets 4 bytes wide in CDF-1 and 8 otherwise.
#include "netcdf_extent.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <vector>

namespace pbvr::vtk::detail {
namespace {

constexpr std::uint64_t kDimensionTag = 0x0A;
constexpr std::uint64_t kVariableTag = 0x0B;
constexpr std::uint64_t kAttributeTag = 0x0C;
constexpr std::uint64_t kStreaming = 0xFFFFFFFF;  // numrecs of a file still being written
constexpr std::uint64_t kTooLarge = std::numeric_limits<std::uint64_t>::max();

std::uint64_t multiply(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kTooLarge / a) return kTooLarge;
  return a * b;
}

std::uint64_t add(std::uint64_t a, std::uint64_t b) {
  return b > kTooLarge - a ? kTooLarge : a + b;
}

std::uint64_t padded(std::uint64_t bytes) {
  return add(bytes, 3) & ~std::uint64_t{3};
}

// Bytes per value of a NetCDF type (1 byte .. 11 uint64), 0 for no type.
std::uint64_t typeSize(std::uint64_t type) {
  constexpr std::uint64_t kSizes[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
  return type < std::size(kSizes) ? kSizes[type] : 0;
}

class HeaderReader {
 public:
  HeaderReader(std::ifstream& file, int version)
      : file_(file), countWidth_(version == 5 ? 8 : 4), offsetWidth_(version == 1 ? 4 : 8) {}

  bool ok() const { return ok_; }
  void fail() { ok_ = false; }

  std::uint64_t word() { return read(4); }
  std::uint64_t count() { return read(countWidth_); }
  std::uint64_t offset() { return read(offsetWidth_); }
  void skip(std::uint64_t bytes) {
    if (bytes >= static_cast<std::uint64_t>(std::numeric_limits<std::streamoff>::max())) fail();
    if (ok_) file_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
    ok_ = ok_ && static_cast<bool>(file_);
  }
  void skipName() { skip(padded(count())); }

  // An attribute list (absent, or a tag, a count and the attributes).
  void skipAttributes() {
    const std::uint64_t tag = word();
    const std::uint64_t attributes = count();
    if (tag != kAttributeTag && (tag != 0 || attributes != 0)) fail();
    for (std::uint64_t a = 0; ok_ && a < attributes; ++a) {
      skipName();
      const std::uint64_t size = typeSize(word());
      if (size == 0) fail();
      skip(padded(multiply(count(), size)));
    }
  }

 private:
  std::uint64_t read(int width) {
    unsigned char bytes[8] = {};
    if (ok_) file_.read(reinterpret_cast<char*>(bytes), width);
    ok_ = ok_ && static_cast<bool>(file_);
    std::uint64_t value = 0;
    for (int i = 0; i < width; ++i) value = value << 8 | bytes[i];
    return value;
  }

  std::ifstream& file_;
  const int countWidth_;
  const int offsetWidth_;
  bool ok_ = true;
};

struct RecordVariable {
  std::uint64_t begin, bytesPerRecord, paddedBytesPerRecord;
};

}  // namespace

NetcdfExtent classicNetcdfExtent(const std::string& path) {
  NetcdfExtent extent;
  std::ifstream file(path, std::ios::binary);
  char magic[4] = {};
  file.read(magic, 4);
  if (!file || magic[0] != 'C' || magic[1] != 'D' || magic[2] != 'F' ||
      (magic[3] != 1 && magic[3] != 2 && magic[3] != 5)) {
    return extent;
  }
  extent.classic = true;
  HeaderReader header(file, magic[3]);
  const std::uint64_t records = header.count();

  std::vector<std::uint64_t> dimensionLengths;
  const std::uint64_t dimensionTag = header.word();
  const std::uint64_t dimensions = header.count();
  if (dimensionTag != kDimensionTag && (dimensionTag != 0 || dimensions != 0)) header.fail();
  for (std::uint64_t d = 0; header.ok() && d < dimensions; ++d) {
    header.skipName();
    dimensionLengths.push_back(header.count());
  }
  header.skipAttributes();

  const std::uint64_t variableTag = header.word();
  const std::uint64_t variables = header.count();
  if (variableTag != kVariableTag && (variableTag != 0 || variables != 0)) header.fail();
  std::vector<RecordVariable> recordVariables;
  for (std::uint64_t v = 0; header.ok() && v < variables; ++v) {
    header.skipName();
    const std::uint64_t rank = header.count();
    std::uint64_t values = 1;
    bool isRecord = false;
    for (std::uint64_t r = 0; header.ok() && r < rank; ++r) {
      const std::uint64_t dimension = header.count();
      if (dimension >= dimensionLengths.size()) {
        header.fail();
      } else if (dimensionLengths[dimension] == 0) {
        isRecord = isRecord || r == 0;  // only the first dimension may be the record one
      } else {
        values = multiply(values, dimensionLengths[dimension]);
      }
    }
    header.skipAttributes();
    const std::uint64_t size = typeSize(header.word());
    const std::uint64_t paddedBytes = header.count();  // "vsize"
    const std::uint64_t begin = header.offset();
    if (size == 0) header.fail();
    const std::uint64_t bytes = multiply(values, size);
    if (isRecord) {
      recordVariables.push_back({begin, bytes, paddedBytes});
    } else {
      extent.dataEnd = std::max(extent.dataEnd, add(begin, bytes));
    }
  }
  if (!header.ok()) return extent;
  extent.headerComplete = true;
  if (records == 0 || records == kStreaming || recordVariables.empty()) return extent;

  // A record holds every record variable, each padded to 4 bytes, except that
  // a lone record variable is not padded.
  std::uint64_t recordSize = 0;
  for (const RecordVariable& variable : recordVariables)
    recordSize = add(recordSize, recordVariables.size() == 1 ? variable.bytesPerRecord
                                                             : variable.paddedBytesPerRecord);
  for (const RecordVariable& variable : recordVariables) {
    const std::uint64_t lastRecord = add(variable.begin, multiply(records - 1, recordSize));
    extent.dataEnd = std::max(extent.dataEnd, add(lastRecord, variable.bytesPerRecord));
  }
  return extent;
}

}  // namespace pbvr::vtk::detail
