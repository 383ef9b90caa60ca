// pbvr::vtk: the VTK adapter in one include (grids in memory, files).
#pragma once

#include "pbvr/vtk/convert.hpp"
#include "pbvr/vtk/io.hpp"
