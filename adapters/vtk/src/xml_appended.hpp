// A check of a VTK XML file's raw appended arrays before VTK reads them: each
// array's size header (and, compressed, its block table) is read by VTK and
// trusted, so a block size of 0 divides by zero and a size past the file
// reads past it (tests/fuzz/corpus/vtk_xml/). Inline and base64 data pass
// unchecked.
#pragma once

#include <string>

namespace pbvr::vtk::detail {

/// Empty when every raw appended array's header fits the file, or when the
/// file is not one this check understands; otherwise what is wrong.
std::string checkXmlAppended(const std::string& path);

}  // namespace pbvr::vtk::detail
