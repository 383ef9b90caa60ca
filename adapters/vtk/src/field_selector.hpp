// Field selectors ("NAME", "NAME:magnitude", "NAME:1", "NAME:y") resolved
// against the arrays of the blocks.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "blocks.hpp"

class vtkDataArray;

namespace pbvr::vtk::detail {

enum class Pick { Component, Magnitude };

/// One output field: which array, and how its tuples become scalars.
struct FieldRequest {
  std::string name;  // of the output field: the selector as written
  std::string arrayName;
  bool cellData = false;
  Pick pick = Pick::Component;
  int component = 0;
  int components = 1;

  /// The array in `block` (present: resolveSelector checked every block).
  vtkDataArray* arrayIn(const Block& block) const;
};

/// The numeric point (or cell) array `name` of `grid`, or null.
vtkDataArray* findArray(vtkUnstructuredGrid* grid, const std::string& name, bool cellData);

/// A numeric array that every block has, with its number of components.
struct CommonArray {
  std::string name;
  int components = 1;
};
/// The numeric point (or cell) arrays present in every block with the same
/// number of components, in the first block's order.
std::vector<CommonArray> commonArrays(const std::vector<Block>& blocks, bool cellData);

/// Throws UnknownFieldError listing the arrays present when `selector` names
/// no common array or a component the array does not have.
FieldRequest resolveSelector(const std::string& selector, const std::vector<Block>& blocks);

/// Every common point array, then every common cell array whose name no point
/// array has, each by its name (vectors by magnitude).
std::vector<FieldRequest> everyArray(const std::vector<Block>& blocks);

}  // namespace pbvr::vtk::detail
