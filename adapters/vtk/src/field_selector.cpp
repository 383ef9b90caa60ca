#include "field_selector.hpp"

#include <algorithm>
#include <charconv>
#include <optional>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include "pbvr/vtk/convert.hpp"

namespace pbvr::vtk::detail {
namespace {

vtkDataSetAttributes* attributes(vtkUnstructuredGrid* grid, bool cellData) {
  return cellData ? static_cast<vtkDataSetAttributes*>(grid->GetCellData())
                  : static_cast<vtkDataSetAttributes*>(grid->GetPointData());
}

std::optional<CommonArray> findCommon(const std::vector<CommonArray>& arrays,
                                      const std::string& name) {
  const auto found = std::find_if(arrays.begin(), arrays.end(),
                                  [&](const CommonArray& array) { return array.name == name; });
  if (found == arrays.end()) return std::nullopt;
  return *found;
}

std::string describe(const std::vector<CommonArray>& arrays) {
  if (arrays.empty()) return "none";
  std::string text;
  for (const CommonArray& array : arrays) {
    if (!text.empty()) text += ", ";
    text += array.name;
    if (array.components > 1) text += " (" + std::to_string(array.components) + " components)";
  }
  return text;
}

// "magnitude", "x"/"y"/"z" or a component number; nullopt for anything else.
std::optional<std::pair<Pick, int>> parseSuffix(std::string_view suffix) {
  if (suffix == "magnitude") return std::pair{Pick::Magnitude, 0};
  if (suffix == "x" || suffix == "y" || suffix == "z")
    return std::pair{Pick::Component, suffix[0] - 'x'};
  int component = 0;
  const auto [end, error] =
      std::from_chars(suffix.data(), suffix.data() + suffix.size(), component);
  if (error != std::errc{} || end != suffix.data() + suffix.size() || component < 0)
    return std::nullopt;
  return std::pair{Pick::Component, component};
}

FieldRequest wholeArray(const std::string& name, const CommonArray& array, bool cellData) {
  return {name, array.name,      cellData, array.components > 1 ? Pick::Magnitude : Pick::Component,
          0,    array.components};
}

}  // namespace

vtkDataArray* findArray(vtkUnstructuredGrid* grid, const std::string& name, bool cellData) {
  return attributes(grid, cellData)->GetArray(name.c_str());
}

vtkDataArray* FieldRequest::arrayIn(const Block& block) const {
  return findArray(block.grid, arrayName, cellData);
}

std::vector<CommonArray> commonArrays(const std::vector<Block>& blocks, bool cellData) {
  std::vector<CommonArray> arrays;
  if (blocks.empty()) return arrays;
  vtkDataSetAttributes* first = attributes(blocks.front().grid, cellData);
  for (int i = 0; i < first->GetNumberOfArrays(); ++i) {
    vtkDataArray* array = first->GetArray(i);  // null for string and other non-numeric arrays
    if (array == nullptr || array->GetName() == nullptr) continue;
    const int components = array->GetNumberOfComponents();
    const bool everywhere = std::all_of(blocks.begin(), blocks.end(), [&](const Block& block) {
      vtkDataArray* other = findArray(block.grid, array->GetName(), cellData);
      return other != nullptr && other->GetNumberOfComponents() == components;
    });
    if (everywhere) arrays.push_back({array->GetName(), components});
  }
  return arrays;
}

FieldRequest resolveSelector(const std::string& selector, const std::vector<Block>& blocks) {
  const std::vector<CommonArray> pointArrays = commonArrays(blocks, false);
  const std::vector<CommonArray> cellArrays = commonArrays(blocks, true);
  if (const auto array = findCommon(pointArrays, selector))
    return wholeArray(selector, *array, false);
  if (const auto array = findCommon(cellArrays, selector))
    return wholeArray(selector, *array, true);

  const std::string present =
      " (point arrays: " + describe(pointArrays) + "; cell arrays: " + describe(cellArrays) + ")";
  const std::size_t colon = selector.rfind(':');
  if (colon != std::string::npos) {
    const std::string base = selector.substr(0, colon);
    const std::string_view suffix = std::string_view(selector).substr(colon + 1);
    auto array = findCommon(pointArrays, base);
    const bool cellData = !array;
    if (!array) array = findCommon(cellArrays, base);
    if (array) {
      const auto pick = parseSuffix(suffix);
      if (!pick || pick->second >= array->components) {
        const std::string last = std::to_string(array->components - 1);
        throw UnknownFieldError("field '" + selector + "': array '" + base + "' has " +
                                std::to_string(array->components) + " component(s) (select " +
                                base + ", " + base + ":magnitude or " + base + ":N with N in 0.." +
                                last + "; x, y, z name 0, 1, 2)");
      }
      return {selector, base, cellData, pick->first, pick->second, array->components};
    }
  }
  throw UnknownFieldError("no array '" + selector + "'" + present);
}

std::vector<FieldRequest> everyArray(const std::vector<Block>& blocks) {
  std::vector<FieldRequest> requests;
  const std::vector<CommonArray> pointArrays = commonArrays(blocks, false);
  for (const CommonArray& array : pointArrays)
    requests.push_back(wholeArray(array.name, array, false));
  for (const CommonArray& array : commonArrays(blocks, true)) {
    if (!findCommon(pointArrays, array.name))
      requests.push_back(wholeArray(array.name, array, true));
  }
  return requests;
}

}  // namespace pbvr::vtk::detail
