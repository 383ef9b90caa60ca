// gmsh meshes (built with PBVR_WITH_GMSH): the RFA geometry and the simple
// domains the verification tests refine.
#pragma once

#include "rfa/mesh.hpp"
#include "rfa/parameters.hpp"

namespace rfa {

/// The liver block minus the needle and the vessel, refined around the tip
/// and the vessel wall; tags kElectrode, kShaft, kVessel, kOuter.
/// The block is centred on the origin; the needle's axis is the z axis, from
/// the top face (z = blockSize/2) down to a hemispherical end whose apex is
/// tipDepth below it; kElectrode is the needle surface within tipLength of
/// the apex, kShaft the rest. The vessel runs along x through the whole
/// block, its axis at y = vesselOffset and at the height of the exposed
/// tip's middle. The vessel has no opening surfaces: the block faces have
/// holes there, and the points on the holes' rims are kVessel | kOuter (both
/// at T_b; 0 V). Sizes: a far size s, s/10 within tipLength/10 of the tip,
/// s/5 at the shaft, s/4 at the vessel wall, at least 10 elements around the
/// needle; s is fitted until the count is within 10 % of targetTets (at most
/// four meshes; 55k tets take about 1.5 s, 1M about 10 s).
/// Throws std::invalid_argument for an impossible geometry and
/// std::runtime_error when gmsh fails.
Mesh meshLiverBlock(const Geometry& geometry);

/// An unstructured mesh of the box [0,lx]x[0,ly]x[0,lz] with element size h;
/// every boundary point tagged kOuter.
Mesh meshBox(double lx, double ly, double lz, double h);

/// The shell r0 <= |x| <= r1 around the origin, element size h at r0 growing
/// to growth*h at r1; the inner sphere's points kElectrode, the outer's kOuter.
Mesh meshSphericalShell(double r0, double r1, double h, double growth = 1.0);

}  // namespace rfa
