// pbvr-render: the command line, parsed into a plain struct.
//
// Parsing only checks the command line itself (spellings, number syntax,
// value ranges, RenderSettings::validate); whatever needs the mesh (field
// names, the camera, the scalar range) is resolved by the caller.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "command_line.hpp"
#include "display_wall.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "tf_design.hpp"

namespace pbvr::cli {

/// A command line that cannot run: an unknown option, a missing or bad value.
/// pbvr-render exits with status 2 for these and 1 for failures at run time.
using UsageError = tools::UsageError;

/// How a cell array of a VTK file becomes the rendered field (--cell-data).
enum class CellData { Average, Constant };

struct Options {
  std::string meshPath;
  std::string outputPath;
  /// Empty: the mesh's first field. For VTK files a selector (NAME, NAME:magnitude,
  /// NAME:N, NAME:x) of a point or cell array.
  std::string fieldName;
  CellData cellData = CellData::Average;
  /// --info: describe the mesh instead of rendering (no -o needed).
  bool info = false;
  /// A preset name, else an existing file (TransferFunction::load).
  std::string transferFunction = "rainbow";
  /// --settings: a pbvr-view settings file (tools/common/view_settings.hpp).
  std::string settingsPath;
  /// The settings file's transfer function, when --tf and --opacity were not
  /// given: it replaces `transferFunction`.
  std::optional<tools::TfDesign> tfDesign;
  /// Peak opacity of a preset's ramp, in [0, 1].
  float maxOpacity = 1.0f;
  bool maxOpacitySet = false;  // --opacity was given (an error with a TF file)
  /// Scalar range of the TF; min <= max. Unset: the TF file's range, else the field's.
  std::optional<std::pair<float, float>> range;
  /// Size, subpixel level, budget, seed, classification, background, depth
  /// enhancement, Gaussian and threads; validated.
  RenderSettings settings;
  BackendKind backend = BackendKind::Auto;

  // Camera. Without `eye`, the camera orbits `target` (default: the centre of
  // the mesh) at `distance` (default: the framing distance).
  double azimuthDegrees = 0.0;
  double elevationDegrees = 0.0;
  std::optional<double> distance;
  std::optional<Vec3> eye;
  std::optional<Vec3> target;
  std::optional<Vec3> up;
  double fovYDegrees = 30.0;
  Projection projection = Projection::Perspective;
  std::optional<double> nearPlane;
  std::optional<double> farPlane;

  /// Frames averaged with consecutive seeds (ProgressiveRenderer), >= 1.
  int frames = 1;
  bool framesSet = false;
  /// The opacity-correct model (the default) without --unit-distance: the
  /// unit distance is taken from the mesh (its diagonal / cbrt(cells)).
  bool unitDistanceFromMesh = false;
  /// --target-error: average frames until the estimated RMSE is below it (0: off).
  double targetError = 0.0;
  /// --time-budget: average frames until they took this many ms (0: off).
  double timeBudgetMs = 0.0;
  /// --adaptive: the frame loop's frames after the 4th render where the error
  /// is (StopRule::adaptive).
  bool adaptive = false;
  /// Write the exact reference image (renderReference) instead of PBVR's.
  bool reference = false;
  /// Reference: rays per pixel = referenceRays^2.
  int referenceRays = 4;
  bool unitDistanceSet = false;  // --unit-distance was given (needs --density opacity)

  /// --tiles: a display wall; settings.width/height are then the whole
  /// wall's, and outputPath holds "%d" (the tile index) when it has several tiles.
  std::optional<DisplayWall> wall;
  /// --overview: the assembled wall (tiles and black mullions), empty: none.
  std::string overviewPath;
  /// Under mpirun: how one mesh file is cut into the ranks' parts (a
  /// pbvr::mpi::Partition name; empty: metis when built with it, else rcb),
  /// and the compositing (a pbvr::mpi::Compositing name).
  std::string partition;
  std::string compositing = "auto";

  /// Where the stats JSON (tools::statsJson) goes: empty = nowhere, "-" = stdout.
  std::string statsPath;
  bool quiet = false;
  bool help = false;
  bool version = false;
};

/// Parses the arguments after the program name. Accepts `--name value` and
/// `--name=value`; an option's value may start with '-' (`--azimuth -30`).
/// --help and --version end parsing where they stand, so the rest of the line
/// is not checked. Throws UsageError with a one-line message.
Options parseOptions(int argc, const char* const* argv);

/// The --help text: every option with its default.
std::string helpText();

}  // namespace pbvr::cli
