#include "vtu_writer.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace rfa::app {
namespace {

void writeArray(std::ofstream& out, const NamedValues& field, std::size_t expected,
                const char* what) {
  if (field.values.size() != expected)
    throw std::runtime_error(std::string(what) + " field '" + field.name + "' has " +
                             std::to_string(field.values.size()) + " values, expected " +
                             std::to_string(expected));
  out << "<DataArray type=\"Float64\" Name=\"" << field.name << "\" format=\"ascii\">\n";
  char number[32];
  for (const double value : field.values) {
    std::snprintf(number, sizeof number, "%.9g\n", value);
    out << number;
  }
  out << "</DataArray>\n";
}

}  // namespace

void writeVtu(const std::string& path, const Mesh& mesh, const std::vector<NamedValues>& pointData,
              const std::vector<NamedValues>& cellData) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const std::size_t points = static_cast<std::size_t>(mesh.pointCount());
  const std::size_t cells = static_cast<std::size_t>(mesh.tetCount());
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << points << "\" NumberOfCells=\"" << cells << "\">\n<PointData>\n";
  for (const NamedValues& field : pointData) writeArray(out, field, points, "point");
  out << "</PointData>\n<CellData>\n";
  for (const NamedValues& field : cellData) writeArray(out, field, cells, "cell");
  out << "</CellData>\n<Points>\n"
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  char line[96];
  for (std::size_t p = 0; p < points; ++p) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", mesh.points[3 * p],
                  mesh.points[3 * p + 1], mesh.points[3 * p + 2]);
    out << line;
  }
  out << "</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c)
    out << mesh.tets[4 * c] << ' ' << mesh.tets[4 * c + 1] << ' ' << mesh.tets[4 * c + 2] << ' '
        << mesh.tets[4 * c + 3] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= cells; ++c) out << 4 * c << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) out << "10\n";  // VTK_TETRA
  out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  if (!out.flush()) throw std::runtime_error("writing " + path + " failed");
}

}  // namespace rfa::app
