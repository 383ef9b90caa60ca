// bench_vtk_peers: the command line.
//
// The scene options and their defaults are pbvr-render's (tools/pbvr-render),
// so that the same words give the same scene; the rest chooses the mappers,
// the timing and the outputs.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command_line.hpp"
#include "pbvr/color.hpp"

namespace pbvr::peers {

/// A command line that cannot run; the program exits with status 2 for these
/// and 1 for failures at run time.
using UsageError = tools::UsageError;

enum class MapperKind { ProjectedTetrahedra, ZSweep, RayCast };

/// The short name used on the command line, in file names and in the CSV.
const char* mapperName(MapperKind mapper);

/// What the ZSweep and ray-cast mappers integrate each ray segment with.
enum class IntegratorKind {
  /// vtkUnstructuredGridPartialPreIntegration (Moreland & Angel 2004): the
  /// segment is split at every TF control point, each piece integrated in
  /// closed form with a tabulated psi. The default here.
  PartialPreIntegration,
  /// vtkUnstructuredGridPreIntegration: VTK 9.1's own default for one
  /// independent point scalar, a 3D table over (front, back, length).
  PreIntegration,
  /// vtkUnstructuredGridLinearRayIntegrator: psi computed exactly, slowest.
  Linear,
  /// None set: the mapper picks its own at render time.
  VtkDefault,
};

const char* integratorName(IntegratorKind integrator);

/// How pbvr's TF opacities become VTK's scalar opacities.
enum class OpacityInput {
  /// VTK gets -ln(1 - alpha) (alpha clamped at kMaxCorrectOpacity), so the
  /// attenuation VTK integrates, value / unit distance, is pbvr's
  /// opacity-correct extinction. The default.
  Matched,
  /// VTK gets alpha itself, as a user typing the same TF into VTK would; VTK
  /// then integrates the attenuation alpha / unit distance.
  Raw,
};

struct Options {
  std::string meshPath;
  /// Empty: the file's active point scalars, else its first point array.
  std::string fieldName;
  /// A preset name, else an existing TF file (TransferFunction::load).
  std::string transferFunction = "rainbow";
  float maxOpacity = 1.0f;
  bool maxOpacitySet = false;
  /// Unset: the TF file's range, else the field's min..max.
  std::optional<std::pair<float, float>> range;
  /// World length over which a TF opacity is reached (pbvr's unitDistance).
  double unitDistance = 1.0;
  bool unitDistanceSet = false;
  /// When set, the unit distance is this fraction of the mesh's bounding-box
  /// diagonal instead (it is printed).
  std::optional<double> unitDistanceOfDiagonal;
  int width = 512;
  int height = 512;
  double azimuthDegrees = 0.0;
  double elevationDegrees = 0.0;
  double fovYDegrees = 30.0;
  Rgba background{0.0f, 0.0f, 0.0f, 1.0f};
  std::vector<MapperKind> mappers{MapperKind::ProjectedTetrahedra, MapperKind::ZSweep,
                                  MapperKind::RayCast};
  IntegratorKind integrator = IntegratorKind::PartialPreIntegration;
  OpacityInput opacityInput = OpacityInput::Matched;
  /// Timed frames per mapper (after the untimed warm-up).
  int frames = 5;
  /// Images go to PREFIX_<mapper>.pfm and .png; empty: the mesh file's stem.
  std::string outPrefix;
  /// A PFM of the same size to measure the images against; empty: none.
  std::string referencePath;
  /// CSV file the result lines are appended to (with a header when new).
  std::string csvPath;
  bool help = false;
};

/// Parses the arguments after the program name. Throws UsageError.
Options parseOptions(int argc, const char* const* argv);

std::string helpText();

}  // namespace pbvr::peers
