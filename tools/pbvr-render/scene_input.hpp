// pbvr-render: what the mesh and the options resolve into before a frame (the
// transfer function, the field, its range, the unit distance); pbvr-view
// resolves them the same way, so both render the same image.
#pragma once

#include <string>

#include "options.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr::cli {

/// The TF of --tf (a preset wins over a file of the same name: write ./hot
/// for the file), or the
/// settings file's design. Resolved before the mesh is read, so a misspelt
/// preset fails at once. Throws UsageError for neither a file nor a preset.
TransferFunction loadTransferFunction(const Options& options);

/// The field to render: --field, else the mesh's first. Throws UsageError
/// for a field the mesh does not have, InvalidMeshError for a mesh without one.
std::string chooseField(const Options& options, const TetMesh& mesh);

/// Sets the TF's range: --range, else a TF file's own range, else the
/// field's (a constant field's widened a little, since min < max).
void setRange(TransferFunction& tf, const Options& options, const Scene& scene);

/// As ParaView's scalar opacity unit distance: the mesh's diagonal over the
/// cube root of its cell count, about one cell across.
double unitDistanceOfMesh(const Scene& scene);

}  // namespace pbvr::cli
