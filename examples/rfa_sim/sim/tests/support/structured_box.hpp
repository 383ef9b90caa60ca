// A structured tet mesh of a cube, for the tests that must run without gmsh
// (the GPU machine has none).
#pragma once

#include "rfa/mesh.hpp"

namespace rfa::test {

/// The cube [-length/2, length/2]^3 cut into n^3 cells of 6 tets each (Kuhn's
/// split, conforming across cells); boundary points tagged kOuter.
Mesh structuredBox(int n, double length);

}  // namespace rfa::test
