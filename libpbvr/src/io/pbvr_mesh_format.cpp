// The pbvr mesh format (.pbvm), documented in docs/mesh-format.md. Numbers
// are written with std::to_chars, the shortest text that reads back to the
// same double, so a write/read round trip is exact to the bit.
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_set>

#include "allocation_failure.hpp"
#include "io/text_scanner.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"

namespace pbvr {
namespace {

constexpr std::string_view kMagic = "pbvr-mesh";
constexpr std::int64_t kVersion = 1;

using detail::FileHandle;
using detail::LineScanner;
using detail::readWholeFile;
using detail::trim;

// Reads "KEYWORD COUNT" with 0 <= COUNT <= `limit`.
std::int64_t readCountLine(LineScanner& scanner, std::string_view keyword, std::int64_t limit) {
  // append() rather than "\"" + std::string: GCC 12 reports a false
  // -Wrestrict for a literal + temporary string (GCC bug 105329).
  const std::string expected = std::string("\"").append(keyword).append(" COUNT\"");
  if (!scanner.nextLine()) scanner.failEndOfFile(expected);
  std::int64_t count = 0;
  if (scanner.word() != keyword || !scanner.number(count) || count < 0 || !scanner.atLineEnd()) {
    scanner.failExpected(expected);
  }
  // Every item takes at least one byte: a larger count is a corrupt file, and
  // allocating for it would exhaust memory.
  if (count > limit) {
    scanner.fail(std::string(keyword) + " " + std::to_string(count) +
                 " is more than the file can hold");
  }
  return count;
}

void appendNumber(std::string& out, double value) {
  char buffer[32];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

void appendNumber(std::string& out, std::int64_t value) {
  char buffer[24];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

// Throws InvalidMeshError for a mesh whose arrays the format cannot describe.
void checkWritable(const TetMesh& mesh) {
  if (mesh.xyz.size() % 3 != 0) {
    throw InvalidMeshError("mesh has " + std::to_string(mesh.xyz.size()) +
                           " coordinates, not a multiple of 3");
  }
  if (mesh.tets.size() % 4 != 0) {
    throw InvalidMeshError("mesh has " + std::to_string(mesh.tets.size()) +
                           " tet indices, not a multiple of 4");
  }
  for (const TetMesh::Field& field : mesh.fields) {
    if (field.name.empty() || field.name != trim(field.name) ||
        field.name.find_first_of("\n\r") != std::string::npos) {
      throw InvalidMeshError("field name '" + field.name +
                             "' cannot be written: it must be non-empty, on one line, without "
                             "leading or trailing blanks");
    }
    if (static_cast<std::int64_t>(field.values.size()) != mesh.pointCount()) {
      throw InvalidMeshError("field '" + field.name + "' has " +
                             std::to_string(field.values.size()) + " values for " +
                             std::to_string(mesh.pointCount()) + " points");
    }
  }
}

TetMesh readPbvrMeshFile(const std::string& path) {
  const std::string text = readWholeFile(path);
  const auto limit = static_cast<std::int64_t>(text.size());
  LineScanner scanner(text, path);
  TetMesh mesh;

  const std::string magicLine =  // append(): see readCountLine
      std::string("\"").append(kMagic).append(" ").append(std::to_string(kVersion)).append("\"");
  if (!scanner.nextLine()) scanner.failEndOfFile(magicLine);
  std::int64_t version = 0;
  if (scanner.word() != kMagic || !scanner.number(version) || !scanner.atLineEnd()) {
    scanner.failExpected(magicLine);
  }
  if (version != kVersion) {
    scanner.fail("format version " + std::to_string(version) + " is not supported (only " +
                 std::to_string(kVersion) + ")");
  }

  const std::int64_t pointCount = readCountLine(scanner, "points", limit);
  mesh.xyz.resize(static_cast<std::size_t>(pointCount) * 3);
  for (std::int64_t point = 0; point < pointCount; ++point) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("point " + std::to_string(point + 1) + " of " +
                            std::to_string(pointCount) + " \"x y z\"");
    }
    double* xyz = &mesh.xyz[static_cast<std::size_t>(point) * 3];
    if (!scanner.number(xyz[0]) || !scanner.number(xyz[1]) || !scanner.number(xyz[2]) ||
        !scanner.atLineEnd()) {
      scanner.failExpected("a point \"x y z\"");
    }
  }

  const std::int64_t cellCount = readCountLine(scanner, "tets", limit);
  mesh.tets.resize(static_cast<std::size_t>(cellCount) * 4);
  for (std::int64_t cell = 0; cell < cellCount; ++cell) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("tet " + std::to_string(cell + 1) + " of " + std::to_string(cellCount) +
                            " \"a b c d\"");
    }
    std::int64_t* corners = &mesh.tets[static_cast<std::size_t>(cell) * 4];
    for (int corner = 0; corner < 4; ++corner) {
      if (!scanner.number(corners[corner])) scanner.failExpected("a tet \"a b c d\" (integers)");
    }
    if (!scanner.atLineEnd()) scanner.failExpected("a tet \"a b c d\" (integers)");
  }

  std::unordered_set<std::string> names;
  while (scanner.nextLine()) {
    if (scanner.word() != "field" || scanner.atLineEnd()) {
      scanner.failExpected("\"field NAME\" or the end of the file");
    }
    TetMesh::Field field{std::string(scanner.rest()), {}};
    if (!names.insert(field.name).second) {
      scanner.fail("field '" + field.name + "' appears twice");
    }
    field.values.resize(static_cast<std::size_t>(pointCount));
    for (std::int64_t point = 0; point < pointCount; ++point) {
      if (!scanner.nextLine()) {
        scanner.failEndOfFile("value " + std::to_string(point + 1) + " of " +
                              std::to_string(pointCount) + " of field '" + field.name + "'");
      }
      if (!scanner.number(field.values[point]) || !scanner.atLineEnd()) {
        scanner.failExpected("one value of field '" + field.name + "'");
      }
    }
    mesh.fields.push_back(std::move(field));
  }
  return mesh;
}

void writePbvrMeshFile(const std::string& path, const TetMesh& mesh) {
  std::string out;
  // About 20 bytes per number is what to_chars writes for full-precision doubles.
  out.reserve(64 + 20 * (mesh.xyz.size() + mesh.tets.size() +
                         mesh.fields.size() * static_cast<std::size_t>(mesh.pointCount())));
  out.append(kMagic).append(" ");
  appendNumber(out, kVersion);
  out.append("\npoints ");
  appendNumber(out, mesh.pointCount());
  out += '\n';
  for (std::size_t i = 0; i < mesh.xyz.size(); i += 3) {
    appendNumber(out, mesh.xyz[i]);
    out += ' ';
    appendNumber(out, mesh.xyz[i + 1]);
    out += ' ';
    appendNumber(out, mesh.xyz[i + 2]);
    out += '\n';
  }
  out.append("tets ");
  appendNumber(out, mesh.cellCount());
  out += '\n';
  for (std::size_t i = 0; i < mesh.tets.size(); i += 4) {
    for (std::size_t corner = 0; corner < 4; ++corner) {
      appendNumber(out, mesh.tets[i + corner]);
      out += corner == 3 ? '\n' : ' ';
    }
  }
  for (const TetMesh::Field& field : mesh.fields) {
    out.append("field ").append(field.name) += '\n';
    for (double value : field.values) {
      appendNumber(out, value);
      out += '\n';
    }
  }

  FileHandle file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw FileError("cannot write '" + path + "': " + std::strerror(errno));
  const bool written = std::fwrite(out.data(), 1, out.size(), file.get()) == out.size();
  // fclose flushes: its failure (a full disk) is a failed write too.
  const bool closed = std::fclose(file.release()) == 0;
  if (!written || !closed) throw FileError("cannot write '" + path + "': " + std::strerror(errno));
}

}  // namespace

TetMesh readPbvrMesh(const std::string& path) {
  return detail::convertAllocationFailure("the mesh read from '" + path + "'",
                                          [&] { return readPbvrMeshFile(path); });
}

void writePbvrMesh(const std::string& path, const TetMesh& mesh) {
  checkWritable(mesh);
  detail::convertAllocationFailure("the text written to '" + path + "'",
                                   [&] { writePbvrMeshFile(path, mesh); });
}

}  // namespace pbvr
