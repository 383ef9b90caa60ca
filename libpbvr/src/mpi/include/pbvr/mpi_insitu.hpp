// pbvr: the in-situ context of a solver that runs on MPI ranks, each holding
// a subdomain (pbvr_mpi; the C API is pbvr/pbvr_mpi.h).
//
// Each rank shares its own points and tets, and the global ids of its cells
// (the solver's global element numbers; default: the ranks' cells numbered
// one rank after the other), in host memory, read in place where the layout
// allows (SceneArrays::Borrow: float32 packed coordinates and fields, int32
// tets), under the lifetime rule of pbvr/insitu.hpp: a shared array stays
// valid, and changes only before updateField. Frames render every rank's
// cells and composite them by depth (DistributedRenderer), so each frame is
// bit-identical to the one a single process renders of the whole mesh with
// the same ids. Rank 0 gathers the whole image (gather()), or each rank keeps
// its region of the layout (the tiles of a wall, say).
//
// Every member function is collective over the communicator: every rank
// calls it, in the same order, with the same arguments except its own arrays.
// A failure on any rank (a bad mesh there) throws on every rank, so none waits
// for another in a collective; the context then keeps what it had.
//
// Not here (yet): device arrays, time budgets, asynchronous and progressive
// frames, which the one-process InSituContext has.
#pragma once

#include <mpi.h>

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pbvr/insitu.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi {

class DistributedInSituContext {
 public:
  /// Duplicates `comm`; collective. `backend`: each rank's (a CUDA rank on
  /// its node-local device, DistributedRenderer).
  explicit DistributedInSituContext(MPI_Comm comm, BackendKind backend = BackendKind::Auto);

  int rank() const { return renderer_.rank(); }
  int size() const { return renderer_.size(); }
  BackendKind backend() { return renderer_.renderer().backend(); }

  /// This rank's subdomain (at least one cell on every rank). `cellIds`:
  /// each cell's id in the whole mesh (copied), or empty: rank r's cells
  /// follow rank r - 1's. Drops the fields shared before. Throws
  /// InvalidMeshError (a bad mesh on any rank) and keeps the previous mesh.
  void shareMesh(const PointsView& points, const TetsView& tets,
                 std::span<const std::int64_t> cellIds = {});
  /// Adds or replaces the field `name` (one value per local point). The
  /// first one shared is rendered until selectField.
  void shareField(std::string_view name, const ArrayView& values);
  /// The field's arrays hold new values.
  void updateField(std::string_view name);
  void selectField(std::string_view name);

  /// Default: Camera::frame of the whole mesh's bounds.
  void setCamera(const Camera& camera);
  /// Default: the "rainbow" preset over the selected field's whole range
  /// (reduced over the ranks at each share and update).
  void setTransferFunction(const TransferFunction& tf,
                           InSituContext::TfRange range = InSituContext::TfRange::Fixed);
  void setSettings(const RenderSettings& settings);
  const RenderSettings& settings() const { return settings_; }
  /// Which rank superimposes which pixels (default: row bands of the
  /// settings' image; a new image size resets it to row bands).
  void setLayout(const DisplayLayout& layout);

  /// A frame: this rank's region of it.
  const Image& render();
  /// The whole last frame on `root`, an empty image elsewhere.
  Image gather(int root = 0);
  const CompositeStats& lastStats() const { return renderer_.lastStats(); }
  /// The whole mesh's cells (the sum over ranks).
  std::int64_t totalCells() const { return totalCells_; }
  MPI_Comm communicator() const { return comm_; }

  /// For a rank whose arguments failed before the context saw them (the C
  /// API's checks), in place of the shareMesh or shareField the others call:
  /// takes part in that call's agreement, so it throws InvalidArgumentError
  /// (`what`) here and FailedOnAnotherRank on the others, and nobody waits.
  [[noreturn]] void failTogether(const std::string& what);

 private:
  void rebuildField(const std::string& name);

  DistributedRenderer renderer_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // the renderer's duplicate
  std::optional<PointsView> points_;
  TetsView tets_;
  std::vector<std::int64_t> cellIds_;
  std::int64_t firstCellId_ = 0, totalCells_ = 0;
  Bounds bounds_;
  struct Field {
    ArrayView values;
    std::optional<Scene> scene;
    float min = 0.0f, max = 0.0f;  // the whole field's
  };
  std::map<std::string, Field, std::less<>> fields_;
  std::optional<Scene> base_;  // the first field's scene: the mesh, its volumes and ids
  std::string selected_;
  std::optional<Camera> camera_;
  TransferFunction tf_ = TransferFunction::preset("rainbow");
  InSituContext::TfRange tfRange_ = InSituContext::TfRange::Field;
  RenderSettings settings_;
  std::optional<DisplayLayout> layout_;
  Image own_;
};

}  // namespace pbvr::mpi
