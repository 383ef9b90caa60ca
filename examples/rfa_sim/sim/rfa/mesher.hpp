// gmsh meshes (built with PBVR_WITH_GMSH): the RFA geometry and the simple
// domains the verification tests refine.
#pragma once

#include "rfa/mesh.hpp"
#include "rfa/parameters.hpp"

namespace rfa {

/// The liver block minus the needle and the vessel, refined around the tip
/// and the vessel wall; tags kElectrode, kShaft, kVessel, kOuter.
/// Throws std::runtime_error when gmsh fails.
Mesh meshLiverBlock(const Geometry& geometry);

/// An unstructured mesh of the box [0,lx]x[0,ly]x[0,lz] with element size h;
/// every boundary point tagged kOuter.
Mesh meshBox(double lx, double ly, double lz, double h);

/// The shell r0 <= |x| <= r1 around the origin, element size h at r0 growing
/// to growth*h at r1; the inner sphere's points kElectrode, the outer's kOuter.
Mesh meshSphericalShell(double r0, double r1, double h, double growth = 1.0);

}  // namespace rfa
