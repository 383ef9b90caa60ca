// bench_vtk_peers: renders pbvr's scene with VTK 9's three unstructured-grid
// volume mappers (projected tetrahedra, ZSweep, ray cast), times them and
// writes their images losslessly, so that their error against pbvr's exact
// reference can be measured. README.md states the matching rules.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridLinearRayIntegrator.h>
#include <vtkUnstructuredGridPartialPreIntegration.h>
#include <vtkUnstructuredGridPreIntegration.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkUnstructuredGridVolumeZSweepMapper.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "command_line.hpp"
#include "options.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/image.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/transfer_function.hpp"
#include "vtk_scene.hpp"

namespace {

using pbvr::peers::IntegratorKind;
using pbvr::peers::MapperKind;
using pbvr::peers::Options;
using pbvr::peers::UsageError;

// As pbvr-render: a preset name wins over a file of the same name.
pbvr::TransferFunction loadTransferFunction(const Options& options) {
  const auto& presets = pbvr::TransferFunction::presetNames();
  if (std::find(presets.begin(), presets.end(), options.transferFunction) != presets.end())
    return pbvr::TransferFunction::preset(options.transferFunction, options.maxOpacity);
  std::error_code error;
  if (!std::filesystem::is_regular_file(options.transferFunction, error))
    throw UsageError("--tf '" + options.transferFunction + "' is neither a file nor a preset");
  if (options.maxOpacitySet)
    throw UsageError("--opacity applies to presets; a TF file sets its own opacities");
  return pbvr::TransferFunction::load(options.transferFunction);
}

// As pbvr-render: --range, else the TF file's range, else the field's; a
// constant field is widened a little so that min < max.
void setRange(pbvr::TransferFunction& tf, const Options& options,
              const pbvr::peers::PeerMesh& mesh) {
  auto [low, high] = options.range           ? *options.range
                     : tf.hasExplicitRange() ? std::pair{tf.rangeMin(), tf.rangeMax()}
                                             : std::pair{mesh.fieldMin, mesh.fieldMax};
  if (low == high) {
    const float halfWidth = std::max(std::abs(low) * 1e-3f, 1e-6f);
    low -= halfWidth;
    high += halfWidth;
  }
  tf.setRange(low, high);
}

vtkSmartPointer<vtkUnstructuredGridVolumeRayIntegrator> makeIntegrator(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::PartialPreIntegration:
      return vtkSmartPointer<vtkUnstructuredGridPartialPreIntegration>::New();
    case IntegratorKind::PreIntegration:
      return vtkSmartPointer<vtkUnstructuredGridPreIntegration>::New();
    case IntegratorKind::Linear:
      return vtkSmartPointer<vtkUnstructuredGridLinearRayIntegrator>::New();
    case IntegratorKind::VtkDefault:
      return nullptr;
  }
  return nullptr;
}

vtkSmartPointer<vtkUnstructuredGridVolumeMapper> makeMapper(MapperKind kind,
                                                            const Options& options) {
  switch (kind) {
    case MapperKind::ProjectedTetrahedra:
      return vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
    case MapperKind::ZSweep: {
      auto mapper = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
      // Left on, both mappers coarsen their image to meet a frame-time target.
      mapper->AutoAdjustSampleDistancesOff();
      mapper->SetImageSampleDistance(1.0f);
      mapper->SetRayIntegrator(makeIntegrator(options.integrator));
      return mapper;
    }
    case MapperKind::RayCast: {
      auto mapper = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
      mapper->AutoAdjustSampleDistancesOff();
      mapper->SetImageSampleDistance(1.0f);
      mapper->SetNumberOfThreads(2);
      mapper->SetRayIntegrator(makeIntegrator(options.integrator));
      return mapper;
    }
  }
  return nullptr;
}

struct MapperRun {
  pbvr::Image image;
  std::vector<double> frameMs;
  double clippingRange[2] = {0.0, 0.0};
  long long coveredPixels = 0;  // pixels that differ from the background
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// The window's RGB, row 0 at the top as in pbvr::Image (VTK's row 0 is the bottom).
pbvr::Image readWindow(vtkRenderWindow* window, int width, int height) {
  auto pixels = vtkSmartPointer<vtkFloatArray>::New();
  if (window->GetRGBAPixelData(0, 0, width - 1, height - 1, /*front=*/1, pixels) == VTK_ERROR)
    throw std::runtime_error("cannot read the render window's pixels back");
  pbvr::Image image(width, height);
  const float* rgba = pixels->GetPointer(0);
  for (int y = 0; y < height; ++y) {
    const float* row = rgba + static_cast<std::size_t>(height - 1 - y) * width * 4;
    for (int x = 0; x < width; ++x)
      image.at(x, y) = {row[4 * x], row[4 * x + 1], row[4 * x + 2], 1.0f};
  }
  return image;
}

MapperRun runMapper(MapperKind kind, const Options& options, const pbvr::peers::PeerMesh& mesh,
                    vtkVolumeProperty* property, const pbvr::Camera& camera) {
  const vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper = makeMapper(kind, options);
  mapper->SetInputData(mesh.tetrahedra);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray(mesh.fieldName.c_str());
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  auto vtkCam = vtkSmartPointer<vtkCamera>::New();
  pbvr::peers::applyCamera(camera, vtkCam);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(options.background.r, options.background.g, options.background.b);
  renderer->AddVolume(volume);
  // A camera of our own: the renderer resets only a camera it creates itself.
  renderer->SetActiveCamera(vtkCam);

  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  // One sample per pixel, as the ray casters take; multisampling would
  // smooth only the PT mapper's triangle edges.
  window->SetMultiSamples(0);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);

  // The first frame builds the mappers' view-independent caches (PT's vertex
  // colours and cell centres, the integrator's tables, the ray caster's face
  // lists) and compiles shaders. PT, cheap per frame, gets a second one so that
  // its sort's and framebuffer's allocations are surely behind it.
  const int warmUps = kind == MapperKind::ProjectedTetrahedra ? 2 : 1;
  for (int frame = 0; frame < warmUps; ++frame) {
    window->Render();
    window->WaitForCompletion();
  }
  MapperRun run;
  for (int frame = 0; frame < options.frames; ++frame) {
    // As if the view had moved: nothing that depends on it may be reused.
    vtkCam->Modified();
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    window->WaitForCompletion();
    const auto stop = std::chrono::steady_clock::now();
    run.frameMs.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
  }
  vtkCam->GetClippingRange(run.clippingRange);
  run.image = readWindow(window, options.width, options.height);
  // An 8-bit framebuffer: anything more than half a step from the background was drawn.
  const float tolerance = 0.5f / 255.0f;
  for (const pbvr::Rgba& pixel : run.image.pixels) {
    if (std::abs(pixel.r - options.background.r) > tolerance ||
        std::abs(pixel.g - options.background.g) > tolerance ||
        std::abs(pixel.b - options.background.b) > tolerance)
      ++run.coveredPixels;
  }
  return run;
}

std::string outputPrefix(const Options& options) {
  if (!options.outPrefix.empty()) return options.outPrefix;
  return std::filesystem::path(options.meshPath).stem().string();
}

std::string csvHeader() {
  return "mesh,mapper,width,height,frames,median_ms,rmse,psnr,max_abs,bias";
}

std::string csvLine(const Options& options, MapperKind kind, double medianMs,
                    const std::optional<pbvr::ImageError>& error) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%s,%s,%d,%d,%d,%.3f",
                std::filesystem::path(options.meshPath).filename().string().c_str(),
                pbvr::peers::mapperName(kind), options.width, options.height, options.frames,
                medianMs);
  std::string line = buffer;
  if (error) {
    std::snprintf(buffer, sizeof buffer, ",%.6g,%.4f,%.6g,%.6g", error->rmse, error->psnr,
                  error->maxAbs, error->bias);
    line += buffer;
  } else {
    line += ",,,,";
  }
  return line;
}

void appendCsv(const std::string& path, const std::vector<std::string>& lines) {
  std::error_code error;
  const bool fresh =
      !std::filesystem::exists(path, error) || std::filesystem::file_size(path, error) == 0;
  std::ofstream file(path, std::ios::app);
  if (fresh) file << csvHeader() << '\n';
  for (const std::string& line : lines) file << line << '\n';
  if (!file) throw std::runtime_error("cannot write the CSV file " + path);
}

int run(const Options& options) {
  pbvr::TransferFunction tf = loadTransferFunction(options);
  std::optional<pbvr::Image> reference;
  if (!options.referencePath.empty()) {
    reference = pbvr::readPfm(options.referencePath);
    if (reference->width != options.width || reference->height != options.height)
      throw UsageError("--reference " + options.referencePath + " is " +
                       std::to_string(reference->width) + "x" + std::to_string(reference->height) +
                       ", the images are " + std::to_string(options.width) + "x" +
                       std::to_string(options.height));
  }

  const pbvr::peers::PeerMesh mesh = pbvr::peers::readPeerMesh(options.meshPath, options.fieldName);
  setRange(tf, options, mesh);
  const double diagonal = 2.0 * mesh.bounds.radius();
  const double unitDistance = options.unitDistanceOfDiagonal
                                  ? *options.unitDistanceOfDiagonal * diagonal
                                  : options.unitDistance;
  // Exactly pbvr-render's default view.
  const pbvr::Camera camera =
      pbvr::Camera::frame(mesh.bounds, static_cast<double>(options.width) / options.height,
                          options.azimuthDegrees, options.elevationDegrees, options.fovYDegrees);
  camera.validate();
  pbvr::peers::VtkTransfer vtkTransfer;
  const vtkSmartPointer<vtkVolumeProperty> property =
      pbvr::peers::makeVolumeProperty(tf, unitDistance, options.opacityInput, &vtkTransfer);

  std::fprintf(stderr,
               "bench_vtk_peers: %s: %lld cells (%lld tetrahedra after vtkDataSetTriangleFilter), "
               "%lld points, field '%s', TF range [%.9g, %.9g], %zu entries\n",
               options.meshPath.c_str(), static_cast<long long>(mesh.fileCells),
               static_cast<long long>(mesh.tetrahedra->GetNumberOfCells()),
               static_cast<long long>(mesh.points), mesh.fieldName.c_str(), tf.rangeMin(),
               tf.rangeMax(), tf.table().size());
  std::fprintf(
      stderr,
      "bench_vtk_peers: unit distance %.17g (bounding-box diagonal %.17g); VTK gets %s "
      "opacities / %.9g with ScalarOpacityUnitDistance %.17g, %zu control points\n",
      unitDistance, diagonal,
      options.opacityInput == pbvr::peers::OpacityInput::Matched ? "-ln(1 - alpha)" : "alpha",
      vtkTransfer.scale, vtkTransfer.unitDistance, vtkTransfer.controlPoints);
  std::fprintf(stderr,
               "bench_vtk_peers: camera eye (%.9g, %.9g, %.9g) target (%.9g, %.9g, %.9g) up (%g, "
               "%g, %g) fov %g, near %.9g far %.9g; ZSweep and ray cast integrate with %s\n",
               camera.eye[0], camera.eye[1], camera.eye[2], camera.target[0], camera.target[1],
               camera.target[2], camera.up[0], camera.up[1], camera.up[2], camera.fovYDegrees,
               camera.nearPlane, camera.farPlane, pbvr::peers::integratorName(options.integrator));

  const std::string prefix = outputPrefix(options);
  std::vector<std::string> lines;
  std::cout << csvHeader() << '\n';
  for (const MapperKind kind : options.mappers) {
    const char* name = pbvr::peers::mapperName(kind);
    const MapperRun result = runMapper(kind, options, mesh, property, camera);
    const double medianMs = median(result.frameMs);
    const auto [fastest, slowest] =
        std::minmax_element(result.frameMs.begin(), result.frameMs.end());
    std::fprintf(stderr,
                 "bench_vtk_peers: %s: median %.1f ms over %d frames (%.1f..%.1f); clipping range "
                 "used [%.9g, %.9g]; %lld of %d pixels differ from the background\n",
                 name, medianMs, options.frames, *fastest, *slowest, result.clippingRange[0],
                 result.clippingRange[1], result.coveredPixels, options.width * options.height);
    if (result.clippingRange[0] != camera.nearPlane || result.clippingRange[1] != camera.farPlane)
      throw std::runtime_error(std::string(name) + ": VTK changed the clipping range");
    if (result.coveredPixels == 0)
      throw std::runtime_error(std::string(name) + ": the image is blank");

    pbvr::writePfm(prefix + "_" + name + ".pfm", result.image);
    pbvr::writePng(prefix + "_" + name + ".png", result.image);
    std::optional<pbvr::ImageError> error;
    if (reference) {
      error = pbvr::compareImages(result.image, *reference);
      std::fprintf(stderr,
                   "bench_vtk_peers: %s: RMSE %.6g, PSNR %.2f dB, max abs %.6g, bias %.6g\n", name,
                   error->rmse, error->psnr, error->maxAbs, error->bias);
    }
    lines.push_back(csvLine(options, kind, medianMs, error));
    std::cout << lines.back() << std::endl;
  }
  if (!options.csvPath.empty()) appendCsv(options.csvPath, lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvr::tools::runTool("bench_vtk_peers", [&] {
    const Options options = pbvr::peers::parseOptions(argc, argv);
    if (options.help) {
      std::cout << pbvr::peers::helpText();
      return 0;
    }
    return run(options);
  });
}
