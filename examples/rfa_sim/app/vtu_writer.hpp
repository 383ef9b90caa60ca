// The final fields as a VTK XML unstructured grid (.vtu, ASCII), which
// ParaView opens; written without VTK (the GPU machine has none).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rfa/mesh.hpp"

namespace rfa::app {

struct NamedValues {
  std::string name;
  std::vector<double> values;
};

/// Point fields (one value per point) and cell fields (one per tet). Throws
/// std::runtime_error when the file cannot be written or a field's length is off.
void writeVtu(const std::string& path, const Mesh& mesh, const std::vector<NamedValues>& pointData,
              const std::vector<NamedValues>& cellData);

}  // namespace rfa::app
