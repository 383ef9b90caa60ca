#include "insitu_view.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "pbvr/image.hpp"

namespace rfa::app {
namespace {

// pbvr's names of the shared fields, by option name.
const char* fieldName(const std::string& option) {
  return option == "death" ? "death_probability" : "temperature";
}

// The probability of cell death: clear below 0.3, the lesion (> 0.63, the
// summary's threshold) an opaque orange-red shell around a yellow core.
pbvr::TransferFunction deathTransferFunction() {
  return pbvr::TransferFunction::fromControlPoints({{0.0f, {1.0f, 1.0f, 0.6f, 0.0f}},
                                                    {0.3f, {1.0f, 0.9f, 0.3f, 0.0f}},
                                                    {0.63f, {1.0f, 0.5f, 0.1f, 0.35f}},
                                                    {1.0f, {0.8f, 0.1f, 0.05f, 0.8f}}},
                                                   0.0f, 1.0f);
}

// Temperature, 37 to 100 C: clear below 45 C (the tissue around is at body
// temperature and would veil the hot core), then blue to red.
pbvr::TransferFunction temperatureTransferFunction() {
  return pbvr::TransferFunction::fromControlPoints({{0.0f, {0.2f, 0.3f, 1.0f, 0.0f}},
                                                    {0.13f, {0.2f, 0.4f, 1.0f, 0.0f}},
                                                    {0.3f, {0.1f, 0.8f, 0.9f, 0.05f}},
                                                    {0.55f, {0.6f, 0.9f, 0.2f, 0.2f}},
                                                    {0.8f, {1.0f, 0.6f, 0.1f, 0.5f}},
                                                    {1.0f, {0.9f, 0.1f, 0.05f, 0.8f}}},
                                                   37.0f, 100.0f);
}

// Looks at the electrode's tip from the side and a little above, the needle
// upright (+z up), the view 4.4 cm across: the lesion's scale.
pbvr::Camera tipCamera(const Mesh& mesh, int width, int height) {
  pbvr::Vec3 low{1e300, 1e300, 1e300}, high{-1e300, -1e300, -1e300};
  pbvr::Bounds all{low, high};
  for (std::int32_t p = 0; p < mesh.pointCount(); ++p)
    for (int axis = 0; axis < 3; ++axis) {
      const double x = mesh.points[3 * p + axis];
      all.min[axis] = std::min(all.min[axis], x);
      all.max[axis] = std::max(all.max[axis], x);
      if (mesh.pointTags[p] & kElectrode) {
        low[axis] = std::min(low[axis], x);
        high[axis] = std::max(high[axis], x);
      }
    }
  pbvr::Camera camera;
  camera.target = {0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), 0.5 * (low[2] + high[2])};
  const double pi = std::acos(-1.0);
  const double halfHeight = 0.022 * std::max(1.0, static_cast<double>(height) / width);
  const double distance = halfHeight / std::tan(0.5 * camera.fovYDegrees * pi / 180.0);
  const double azimuth = 35.0 * pi / 180.0, elevation = 20.0 * pi / 180.0;
  camera.eye = {camera.target[0] + distance * std::cos(elevation) * std::sin(azimuth),
                camera.target[1] - distance * std::cos(elevation) * std::cos(azimuth),
                camera.target[2] + distance * std::sin(elevation)};
  camera.up = {0.0, 0.0, 1.0};
  camera.fitDepthRange(all);
  return camera;
}

}  // namespace

InSituView::InSituView(const Mesh& mesh, TreatmentRun& run, const ViewSettings& settings)
    : settings_(settings) {
  const std::int64_t points = mesh.pointCount();
  const RenderFields fields = run.renderFields();
  pbvr::RenderSettings render;
  render.width = settings.width;
  render.height = settings.height;
  render.density = pbvr::DensityModel::OpacityCorrect;
  // About one cell of the refined region across (the mesh's smallest cells
  // are there): 0.5 mm, so the lesion's shell reads as a surface.
  render.unitDistance = 0.0005;
  render.particleBudget = 200'000'000;  // a cap in this model
  render.depthEnhancement = true;
  render.background = {1.0f, 1.0f, 1.0f, 1.0f};
  for (const std::string& option : settings.fields) {
    auto context =
        std::make_unique<pbvr::InSituContext>(pbvr::InSituOptions{.backend = settings.backend});
    context->shareMesh(
        pbvr::PointsView::separate(run.pointsX(), run.pointsY(), run.pointsZ(), points),
        pbvr::TetsView::of(run.tets(), mesh.tetCount()));
    const bool death = option == "death";
    context->shareField(
        fieldName(option),
        pbvr::ArrayView::of(death ? fields.deathProbability : fields.temperatureC, points));
    context->setTransferFunction(death ? deathTransferFunction() : temperatureTransferFunction(),
                                 pbvr::InSituContext::TfRange::Fixed);
    context->setCamera(tipCamera(mesh, settings.width, settings.height));
    context->setSettings(render);
    if (settings.gpuShare > 0.0)
      context->setTimeBudget(
          {.share = settings.gpuShare / static_cast<double>(settings.fields.size())});
    contexts_.push_back(std::move(context));
  }
  // With a GPU budget on the CUDA backend, the PNGs are encoded beside the
  // loop, so that the wall time whose share the budget gives the renderer is
  // the solver's and the renderer's (png_writer.hpp). Without one they are
  // written in the loop: on the H200, a frame every step, the thread was no
  // faster (21.6 ms a step against 17.9; encoding two PNGs a frame, not the
  // loop, sets the pace).
  png_ = std::make_unique<PngWriter>(backendName() == "cuda" && settings.gpuShare > 0.0);
}

std::string InSituView::backendName() const {
  if (contexts_.empty()) return "none";
  return contexts_.front()->backend() == pbvr::BackendKind::Cuda ? "cuda" : "cpu";
}

bool InSituView::frameDue() const {
  return std::all_of(contexts_.begin(), contexts_.end(),
                     [](const std::unique_ptr<pbvr::InSituContext>& c) { return c->frameDue(); });
}

FrameReport InSituView::render(const RenderFields& fields, const std::string& directory,
                               int frame) {
  FrameReport report;
  for (std::size_t i = 0; i < contexts_.size(); ++i) {
    pbvr::InSituContext& context = *contexts_[i];
    const std::string& option = settings_.fields[i];
    context.updateField(fieldName(option));
    // Each frame starts on the GPU after the solver's kernels that wrote the fields.
    context.renderAsync(fields.readyEvent);
    context.waitFrame();
    const pbvr::FrameStats& stats = context.stats();
    report.renderMs += stats.gpuMs > 0.0 ? stats.gpuMs : stats.totalMs;
    report.bytesUploaded += stats.bytesUploaded;
    report.bytesConverted += stats.bytesConverted;
    char file[64];
    std::snprintf(file, sizeof file, "/%s_%04d.png", option.c_str(), frame);
    const auto start = std::chrono::steady_clock::now();
    png_->write(directory + file, context.image());
    report.pngMs +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return report;
}

}  // namespace rfa::app
