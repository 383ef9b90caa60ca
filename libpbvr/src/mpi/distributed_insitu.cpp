// pbvr: the in-situ context over MPI ranks (pbvr/mpi_insitu.hpp).
#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "mpi_call.hpp"
#include "pbvr/mpi_insitu.hpp"

namespace pbvr::mpi {

DistributedInSituContext::DistributedInSituContext(MPI_Comm comm, BackendKind backend)
    : renderer_(comm, backend), comm_(renderer_.communicator()) {}

void DistributedInSituContext::failTogether(const std::string& what) {
  mpi::together(comm_, [&] { throw InvalidArgumentError(what); });
  throw InvalidArgumentError(what);  // not reached: together rethrows
}

void DistributedInSituContext::shareMesh(const PointsView& points, const TetsView& tets,
                                         std::span<const std::int64_t> cellIds) {
  Bounds local;
  mpi::together(comm_, [&] {
    if (tets.cellCount < 1) throw InvalidMeshError("every rank needs at least one cell");
    if (!cellIds.empty() && static_cast<std::int64_t>(cellIds.size()) != tets.cellCount)
      throw InvalidArgumentError(std::to_string(cellIds.size()) + " cell ids for " +
                                 std::to_string(tets.cellCount) + " cells");
    // Validates the points and tets (a mesh-only Scene reads them in place)
    // before any rank takes their bounds into the whole mesh's.
    const Scene check(points, tets, SceneArrays::Borrow);
    local = pointBounds(points);
  });
  const Bounds whole = reduceBounds(comm_, local);
  long long cells = tets.cellCount, first = 0, total = 0;
  detail::check(MPI_Exscan(&cells, &first, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Exscan");
  detail::check(MPI_Allreduce(&cells, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
  if (renderer_.rank() == 0) first = 0;  // MPI_Exscan leaves rank 0's undefined
  points_ = points;
  tets_ = tets;
  cellIds_.assign(cellIds.begin(), cellIds.end());
  firstCellId_ = first;
  totalCells_ = total;
  bounds_ = whole;
  fields_.clear();
  base_.reset();
  selected_.clear();
}

void DistributedInSituContext::rebuildField(const std::string& name) {
  Field& field = fields_.at(name);
  const bool fresh = !base_;
  try {
    mpi::together(comm_, [&] {
      const FieldView view{name, field.values};
      if (!base_) {
        const TetMeshView mesh{*points_, tets_, {view}};
        base_.emplace(mesh, name, Subdomain{cellIds_, firstCellId_, bounds_}, SceneArrays::Borrow);
        field.scene = *base_;
      } else {
        field.scene.emplace(*base_, view, SceneArrays::Borrow);
      }
    });
  } catch (...) {
    if (fresh) base_.reset();  // as on the ranks where it failed
    throw;
  }
  float range[2] = {-field.scene->scalarMin(), field.scene->scalarMax()};
  detail::check(MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_FLOAT, MPI_MAX, comm_), "MPI_Allreduce");
  field.min = -range[0];
  field.max = range[1];
}

void DistributedInSituContext::shareField(std::string_view name, const ArrayView& values) {
  if (!points_) throw InvalidArgumentError("share the mesh before its fields");
  const std::string key(name);
  const bool added = !fields_.contains(key);
  const ArrayView before = added ? ArrayView{} : fields_[key].values;
  fields_[key].values = values;
  try {
    rebuildField(key);
  } catch (...) {
    if (added)
      fields_.erase(key);
    else
      fields_[key].values = before;
    throw;
  }
  if (selected_.empty()) selected_ = key;
}

void DistributedInSituContext::updateField(std::string_view name) {
  const auto it = fields_.find(name);
  if (it == fields_.end())
    throw InvalidArgumentError("no field '" + std::string(name) + "' was shared");
  rebuildField(it->first);
}

void DistributedInSituContext::selectField(std::string_view name) {
  const auto it = fields_.find(name);
  if (it == fields_.end())
    throw InvalidArgumentError("no field '" + std::string(name) + "' was shared");
  selected_ = it->first;
}

void DistributedInSituContext::setCamera(const Camera& camera) {
  camera.validate();
  camera_ = camera;
}

void DistributedInSituContext::setTransferFunction(const TransferFunction& tf,
                                                   InSituContext::TfRange range) {
  tf_ = tf;
  tfRange_ = range;
}

void DistributedInSituContext::setSettings(const RenderSettings& settings) {
  settings.validate();
  if (settings.width != settings_.width || settings.height != settings_.height) layout_.reset();
  settings_ = settings;
}

void DistributedInSituContext::setLayout(const DisplayLayout& layout) {
  layout.validate(renderer_.size());
  if (layout.width != settings_.width || layout.height != settings_.height)
    throw InvalidArgumentError("the layout is not for the settings' image size");
  layout_ = layout;
}

const Image& DistributedInSituContext::render() {
  if (!points_) throw InvalidArgumentError("no mesh was shared");
  if (selected_.empty()) throw InvalidArgumentError("no field was shared");
  const Field& field = fields_.at(selected_);
  TransferFunction tf = tf_;
  if (tfRange_ == InSituContext::TfRange::Field) {
    // As InSituContext: a constant field gets a range its table can step over.
    const float narrowest = std::max(1e-30f, 1e-6f * std::abs(field.min));
    tf.setRange(field.min, field.max - field.min >= narrowest ? field.max : field.min + narrowest);
  }
  const Camera camera = camera_.value_or(
      Camera::frame(bounds_, static_cast<double>(settings_.width) / settings_.height));
  if (!layout_)
    layout_ = DisplayLayout::rowBands(settings_.width, settings_.height, renderer_.size());
  own_ = renderer_.render(*field.scene, tf, camera, settings_, *layout_);
  return own_;
}

Image DistributedInSituContext::gather(int root) {
  if (!layout_) throw InvalidArgumentError("no frame was rendered");
  return renderer_.gather(own_, *layout_, root);
}

}  // namespace pbvr::mpi
