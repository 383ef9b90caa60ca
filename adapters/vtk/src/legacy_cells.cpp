#include "legacy_cells.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

namespace pbvr::vtk::detail {
namespace {

std::string upper(std::string word) {
  for (char& c : word) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return word;
}

// Bytes of one value of a legacy data type, 0 for a name this check does not know.
int typeSize(const std::string& type) {
  const std::string t = upper(type);
  if (t == "DOUBLE" || t == "LONG" || t == "UNSIGNED_LONG" || t == "VTKIDTYPE" ||
      t == "VTKTYPEINT64" || t == "VTKTYPEUINT64")
    return 8;
  if (t == "FLOAT" || t == "INT" || t == "UNSIGNED_INT") return 4;
  if (t == "SHORT" || t == "UNSIGNED_SHORT") return 2;
  if (t == "CHAR" || t == "UNSIGNED_CHAR" || t == "BIT") return 1;
  return 0;
}

// The walk VTK does (vtkCellArray::AppendLegacyFormat): a count, then that
// many ids, until the block's `size` values are used up; the cells it finds
// must be the header's `cells`.
std::string walk(std::int64_t cells, std::int64_t size,
                 const std::function<bool(std::int64_t, std::int64_t&)>& value) {
  std::int64_t k = 0, found = 0;
  while (k < size) {
    std::int64_t count = 0;
    if (!value(k, count))
      return "its CELLS block ends after " + std::to_string(found) + " cells, before its " +
             std::to_string(size) + " values";
    if (count < 0 || count > size - k - 1)
      return "cell " + std::to_string(found) + " of its CELLS block claims " +
             std::to_string(count) + " points, past the block's " + std::to_string(size) +
             " values";
    k += 1 + count;
    ++found;
  }
  if (found != cells)
    return "its CELLS block holds " + std::to_string(found) + " cells, its header says " +
           std::to_string(cells);
  return {};
}

}  // namespace

std::string checkLegacyCells(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string line;
  // VTK wants only this prefix (and reads a version it cannot parse as an
  // old one, which has the walk).
  if (!std::getline(file, line) || line.rfind("# vtk DataFile", 0) != 0) return {};
  std::istringstream version(line.size() > 22 ? line.substr(23) : std::string());
  double number = 0.0;
  if ((version >> number) && number >= 5.0) return {};
  std::string title, encoding;
  if (!std::getline(file, title) || !(file >> encoding)) return {};
  const bool binary = upper(encoding) == "BINARY";
  if (!binary && upper(encoding) != "ASCII") return {};
  std::string word;
  // DATASET UNSTRUCTURED_GRID, then POINTS (skipped), then CELLS; anything
  // else before CELLS (a FIELD block, METADATA) ends the check.
  if (!(file >> word) || upper(word) != "DATASET" || !(file >> word)) return {};
  std::int64_t points = 0;
  std::string type;
  if (!(file >> word) || upper(word) != "POINTS" || !(file >> points >> type) || points < 0)
    return {};
  const int bytes = typeSize(type);
  if (bytes == 0) return {};
  if (binary) {
    file.ignore(1);  // the newline after the type
    file.seekg(points * 3 * bytes, std::ios::cur);
  } else {
    double skipped = 0.0;
    for (std::int64_t i = 0; i < 3 * points; ++i)
      if (!(file >> skipped)) return {};
  }
  std::int64_t cells = 0, size = 0;
  if (!(file >> word) || upper(word) != "CELLS" || !(file >> cells >> size) || cells < 0 ||
      size < 0)
    return {};
  if (binary) {
    file.ignore(1);
    // Big-endian int32 values, read a chunk at a time as the walk moves on.
    const std::streampos start = file.tellg();
    constexpr std::int64_t kChunk = 1 << 20;
    std::vector<unsigned char> chunk;
    std::int64_t first = 0;  // the index of chunk's first value
    return walk(cells, size, [&](std::int64_t k, std::int64_t& out) {
      if (k < first || k >= first + static_cast<std::int64_t>(chunk.size() / 4)) {
        first = k;
        chunk.resize(4 * static_cast<std::size_t>(std::min(kChunk, size - k)));
        file.clear();
        file.seekg(start + static_cast<std::streamoff>(4 * k));
        file.read(reinterpret_cast<char*>(chunk.data()),
                  static_cast<std::streamsize>(chunk.size()));
        chunk.resize(static_cast<std::size_t>(file.gcount()) / 4 * 4);
        if (chunk.empty()) return false;
      }
      const unsigned char* b = &chunk[4 * static_cast<std::size_t>(k - first)];
      out = static_cast<std::int32_t>(std::uint32_t{b[0]} << 24 | std::uint32_t{b[1]} << 16 |
                                      std::uint32_t{b[2]} << 8 | b[3]);
      return true;
    });
  }
  // ASCII: the values in order; the walk asks for them in order too.
  std::int64_t next = 0;
  return walk(cells, size, [&](std::int64_t k, std::int64_t& out) {
    for (; next <= k; ++next)
      if (!(file >> out)) return false;
    return true;
  });
}

}  // namespace pbvr::vtk::detail
