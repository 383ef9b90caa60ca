// A check of a legacy VTK file's CELLS block before VTK reads it: VTK 9.1's
// reader walks the cells by the counts in the data without bounds checks, so
// a count that runs past the block's declared size crashes it
// (tests/fuzz/vtk_crashes/). Only the format before version 5 (one array of
// counts and ids) has that walk; version 5 files pass unchecked.
#pragma once

#include <string>

namespace pbvr::vtk::detail {

/// Empty when the file's CELLS block is consistent, or when the file is not
/// one this check understands (VTK then reads and judges it); otherwise what
/// is wrong, for the error message.
std::string checkLegacyCells(const std::string& path);

}  // namespace pbvr::vtk::detail
