// listArrays: the arrays --info shows, with their ranges.
#include <algorithm>
#include <limits>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include "blocks.hpp"
#include "field_selector.hpp"
#include "pbvr/vtk/convert.hpp"

namespace pbvr::vtk {

std::vector<ArrayInfo> listArrays(vtkDataObject* data) {
  const std::vector<vtkUnstructuredGrid*> grids = detail::collectGrids(data);
  std::vector<detail::Block> blocks = detail::blocksWith3DCells(grids);
  // A grid without 3D cells cannot be converted, but its arrays can still be shown.
  if (blocks.empty()) {
    for (vtkUnstructuredGrid* grid : grids) blocks.push_back({grid, 0, 0});
  }
  std::vector<ArrayInfo> arrays;
  for (const bool cellData : {false, true}) {
    for (const detail::CommonArray& common : detail::commonArrays(blocks, cellData)) {
      ArrayInfo info{common.name, cellData, common.components, {}, {}};
      // VTK's range of component -1 is the range of the magnitude.
      const int ranges = common.components > 1 ? common.components + 1 : 1;
      info.ranges.assign(ranges, {std::numeric_limits<double>::infinity(),
                                  -std::numeric_limits<double>::infinity()});
      for (const detail::Block& block : blocks) {
        vtkDataArray* array = detail::findArray(block.grid, common.name, cellData);
        info.valueType = array->GetDataTypeAsString();
        for (int r = 0; r < ranges; ++r) {
          if (array->GetNumberOfTuples() == 0) continue;
          double range[2];
          array->GetRange(range, r < common.components ? r : -1);
          info.ranges[r].first = std::min(info.ranges[r].first, range[0]);
          info.ranges[r].second = std::max(info.ranges[r].second, range[1]);
        }
      }
      arrays.push_back(std::move(info));
    }
  }
  return arrays;
}

}  // namespace pbvr::vtk
