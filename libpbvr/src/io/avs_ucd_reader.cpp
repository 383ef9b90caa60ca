// AVS UCD (ASCII) reader. The whole file is read into memory at once and
// parsed with std::from_chars: iostream extraction per token is an order of
// magnitude slower on meshes of millions of nodes.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "allocation_failure.hpp"
#include "io/text_scanner.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"

namespace pbvr {
namespace {

using detail::LeadingPlus;
using detail::LineScanner;
using detail::readWholeFile;
using detail::trim;

// Maps the file's node ids to zero-based indices. Ids are usually 1..n in
// order; that case needs no hash table.
class NodeIdMap {
 public:
  /// False when `id` is already present.
  bool insert(std::int64_t id) {
    const auto index = count_++;
    if (consecutive_) {
      if (index == 0) first_ = id;
      if (offsetFromFirst(id) == static_cast<std::uint64_t>(index)) return true;
      consecutive_ = false;
      hashed_.reserve(static_cast<std::size_t>(index) * 2 + 16);
      for (std::int64_t i = 0; i < index; ++i) hashed_.emplace(first_ + i, i);
    }
    return hashed_.emplace(id, index).second;
  }

  /// The index of `id`, or -1.
  std::int64_t find(std::int64_t id) const {
    if (consecutive_) {
      const std::uint64_t offset = offsetFromFirst(id);
      return offset < static_cast<std::uint64_t>(count_) ? static_cast<std::int64_t>(offset) : -1;
    }
    const auto it = hashed_.find(id);
    return it == hashed_.end() ? -1 : it->second;
  }

 private:
  // Unsigned arithmetic wraps instead of overflowing for ids far from first_.
  std::uint64_t offsetFromFirst(std::int64_t id) const {
    return static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(first_);
  }

  bool consecutive_ = true;
  std::int64_t first_ = 0;
  std::int64_t count_ = 0;
  std::unordered_map<std::int64_t, std::int64_t> hashed_;
};

struct Component {
  std::string label;
  std::int64_t size = 1;
};

// The field names a component becomes: its label for a scalar; label_0 ..
// label_{n-1} and label_magnitude for a vector.
std::vector<std::string> fieldNames(const Component& component) {
  if (component.size == 1) return {component.label};
  std::vector<std::string> names;
  for (std::int64_t k = 0; k < component.size; ++k) {
    names.push_back(component.label + "_" + std::to_string(k));
  }
  names.push_back(component.label + "_magnitude");
  return names;
}

// The header of a node or cell data section: "ncomp size_1 .. size_ncomp",
// then one "label, unit" line per component.
std::vector<Component> readComponents(LineScanner& scanner, std::int64_t declaredValues,
                                      const std::string& kind) {
  const std::string countsLine = "a " + kind + " data line \"ncomponents size_1 ... size_n\"";
  if (!scanner.nextLine()) scanner.failEndOfFile(countsLine);
  std::int64_t componentCount = 0;
  if (!scanner.number(componentCount) || componentCount < 1 || componentCount > declaredValues) {
    scanner.failExpected(countsLine + " with 1.." + std::to_string(declaredValues) + " components");
  }
  std::vector<Component> components(static_cast<std::size_t>(componentCount));
  std::int64_t total = 0;
  for (auto& component : components) {
    if (!scanner.number(component.size) || component.size < 1) {
      scanner.failExpected(countsLine + " with sizes >= 1");
    }
    total += component.size;
  }
  if (!scanner.atLineEnd()) scanner.failExpected(countsLine);
  if (total != declaredValues) {
    scanner.fail("the " + kind + " data components have " + std::to_string(total) +
                 " values in all, but the header declares " + std::to_string(declaredValues));
  }
  const std::string labelLine = "a " + kind + " data label line \"label, unit\"";
  std::unordered_set<std::string> names;
  for (auto& component : components) {
    if (!scanner.nextLine()) scanner.failEndOfFile(labelLine);
    const std::string_view line = scanner.line();
    component.label = std::string(trim(line.substr(0, line.find(','))));
    if (component.label.empty()) scanner.failExpected(labelLine);
    for (const std::string& name : fieldNames(component)) {
      if (!names.insert(name).second) {
        scanner.fail("label '" + component.label + "' gives the field name '" + name +
                     "' a second time");
      }
    }
  }
  return components;
}

void readNodes(LineScanner& scanner, std::int64_t nodeCount, NodeIdMap& ids, TetMesh& mesh) {
  mesh.xyz.reserve(static_cast<std::size_t>(nodeCount) * 3);
  for (std::int64_t node = 0; node < nodeCount; ++node) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("node line " + std::to_string(node + 1) + " of " +
                            std::to_string(nodeCount) + " \"id x y z\"");
    }
    std::int64_t id = 0;
    double x = 0.0, y = 0.0, z = 0.0;
    if (!scanner.number(id) || !scanner.number(x) || !scanner.number(y) || !scanner.number(z) ||
        !scanner.atLineEnd()) {
      scanner.failExpected("a node line \"id x y z\"");
    }
    if (!ids.insert(id)) scanner.fail("node id " + std::to_string(id) + " appears twice");
    mesh.xyz.insert(mesh.xyz.end(), {x, y, z});
  }
}

void readCells(LineScanner& scanner, std::int64_t cellCount, const NodeIdMap& ids, TetMesh& mesh) {
  const char* const cellLine = "a cell line \"id material type node...\"";
  const char* const tetLine = "a tet line \"id material tet n1 n2 n3 n4\"";
  mesh.tets.reserve(static_cast<std::size_t>(cellCount) * 4);
  for (std::int64_t cell = 0; cell < cellCount; ++cell) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("cell line " + std::to_string(cell + 1) + " of " +
                            std::to_string(cellCount) + " \"id material type node...\"");
    }
    std::int64_t id = 0, material = 0;
    if (!scanner.number(id) || !scanner.number(material)) scanner.failExpected(cellLine);
    const std::string_view type = scanner.word();
    if (type.empty()) scanner.failExpected(cellLine);
    if (type != "tet") {
      scanner.fail("cell type '" + std::string(type) +
                   "' is not supported (only 'tet'; the VTK adapter reads other cells)");
    }
    for (int corner = 0; corner < 4; ++corner) {
      std::int64_t nodeId = 0;
      if (!scanner.number(nodeId)) scanner.failExpected(tetLine);
      const std::int64_t index = ids.find(nodeId);
      if (index < 0) {
        scanner.fail("cell " + std::to_string(id) + " refers to node id " + std::to_string(nodeId) +
                     ", which is not in the node list");
      }
      mesh.tets.push_back(index);
    }
    if (!scanner.atLineEnd()) scanner.failExpected(tetLine);
  }
}

std::string dataLineText(const std::string& kind, std::int64_t values) {
  return "a " + kind + " data line \"id\" and " + std::to_string(values) + " value" +
         (values == 1 ? "" : "s");
}

void readNodeData(LineScanner& scanner, std::int64_t nodeCount, std::int64_t nodeValues,
                  const NodeIdMap& ids, TetMesh& mesh) {
  const std::vector<Component> components = readComponents(scanner, nodeValues, "node");
  const auto points = static_cast<std::size_t>(nodeCount);
  std::vector<std::vector<double>> columns(static_cast<std::size_t>(nodeValues),
                                           std::vector<double>(points));
  std::vector<char> seen(points, 0);
  const std::string dataLine = dataLineText("node", nodeValues);
  for (std::int64_t line = 0; line < nodeCount; ++line) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("node data line " + std::to_string(line + 1) + " of " +
                            std::to_string(nodeCount));
    }
    std::int64_t id = 0;
    if (!scanner.number(id)) scanner.failExpected(dataLine);
    const std::int64_t index = ids.find(id);
    if (index < 0) {
      scanner.fail("node data for node id " + std::to_string(id) +
                   ", which is not in the node list");
    }
    if (seen[index]) scanner.fail("node id " + std::to_string(id) + " has data twice");
    seen[index] = 1;
    for (auto& column : columns) {
      if (!scanner.number(column[index])) scanner.failExpected(dataLine);
    }
    if (!scanner.atLineEnd()) scanner.failExpected(dataLine);
  }
  // nodeCount lines for distinct known ids: every node has its data.
  std::size_t column = 0;
  for (const Component& component : components) {
    const std::vector<std::string> names = fieldNames(component);
    if (component.size == 1) {
      mesh.fields.push_back({names[0], std::move(columns[column++])});
      continue;
    }
    std::vector<double> magnitude(points, 0.0);
    for (std::int64_t k = 0; k < component.size; ++k) {
      std::vector<double>& values = columns[column++];
      for (std::size_t i = 0; i < points; ++i) magnitude[i] += values[i] * values[i];
      mesh.fields.push_back({names[k], std::move(values)});
    }
    for (double& m : magnitude) m = std::sqrt(m);
    mesh.fields.push_back({names.back(), std::move(magnitude)});
  }
}

// Cell data are not rendered, but are parsed so that a corrupt section is
// reported rather than silently accepted.
void skipCellData(LineScanner& scanner, std::int64_t cellCount, std::int64_t cellValues) {
  readComponents(scanner, cellValues, "cell");
  const std::string dataLine = dataLineText("cell", cellValues);
  for (std::int64_t line = 0; line < cellCount; ++line) {
    if (!scanner.nextLine()) {
      scanner.failEndOfFile("cell data line " + std::to_string(line + 1) + " of " +
                            std::to_string(cellCount));
    }
    std::int64_t id = 0;
    double value = 0.0;
    if (!scanner.number(id)) scanner.failExpected(dataLine);
    for (std::int64_t k = 0; k < cellValues; ++k) {
      if (!scanner.number(value)) scanner.failExpected(dataLine);
    }
    if (!scanner.atLineEnd()) scanner.failExpected(dataLine);
  }
}

TetMesh readAvsUcdFile(const std::string& path) {
  const std::string text = readWholeFile(path);
  // Some writers emit a leading '+' on numbers.
  LineScanner scanner(text, path, LeadingPlus::Accept);

  const std::string headerLine = "a header line \"nnodes ncells nnodedata ncelldata nmodeldata\"";
  if (!scanner.nextLine()) scanner.failEndOfFile(headerLine);
  std::int64_t counts[5] = {};
  for (auto& count : counts) {
    if (!scanner.number(count) || count < 0) scanner.failExpected(headerLine);
  }
  if (!scanner.atLineEnd()) scanner.failExpected(headerLine);
  // counts[4], the number of model data, is not used: model data are not rendered.
  const std::int64_t nodeCount = counts[0], cellCount = counts[1];
  const std::int64_t nodeValues = counts[2], cellValues = counts[3];
  // Every declared node, cell and value takes at least one byte of the file:
  // larger counts mean a corrupt header, and allocating for them would
  // exhaust memory.
  const auto textSize = static_cast<std::int64_t>(text.size());
  if (nodeCount > textSize || cellCount > textSize ||
      (nodeCount > 0 && nodeValues > textSize / nodeCount) ||
      (cellCount > 0 && cellValues > textSize / cellCount)) {
    scanner.fail("the header declares " + std::to_string(nodeCount) + " nodes, " +
                 std::to_string(cellCount) + " cells and " + std::to_string(nodeValues) + "/" +
                 std::to_string(cellValues) +
                 " node/cell data values, more than the file can hold");
  }

  TetMesh mesh;
  NodeIdMap ids;
  readNodes(scanner, nodeCount, ids, mesh);
  readCells(scanner, cellCount, ids, mesh);
  if (nodeValues > 0) readNodeData(scanner, nodeCount, nodeValues, ids, mesh);
  if (cellValues > 0) skipCellData(scanner, cellCount, cellValues);
  return mesh;
}

}  // namespace

TetMesh readAvsUcd(const std::string& path) {
  return detail::convertAllocationFailure("the mesh read from '" + path + "'",
                                          [&] { return readAvsUcdFile(path); });
}

}  // namespace pbvr
