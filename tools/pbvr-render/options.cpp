// pbvr-render: command-line parsing.
#include "options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "cli_numbers.hpp"
#include "cli_text.hpp"
#include "command_line.hpp"
#include "pbvr/error.hpp"
#include "pbvr/transfer_function.hpp"
#include "view_settings.hpp"

namespace pbvr::cli {

namespace {

using namespace std::string_literals;
using tools::parseCount;
using tools::parseDouble;
using tools::parseFloat;
using tools::parseInteger;
using tools::parseIntegerInRange;
using tools::parseNumberList;
using tools::parseWhole;
using tools::split;
using tools::throwBadValue;

// In opacity-correct mode the TF and the view set the particle count and the
// budget only caps it: a cap that binds biases the image, so the default is
// one that only a runaway setting (a tiny unit distance) reaches.
constexpr std::uint64_t kDefaultOpacityCap = 1'000'000'000;
constexpr double kDefaultTargetError = 0.01;
constexpr double kDefaultTimeBudgetMs = 500.0;

/// A finite number > 0 (--target-error, --time-budget).
double parsePositive(std::string_view option, std::string_view value) {
  const double number = parseDouble(option, value, "a number > 0");
  if (!(number > 0.0) || !std::isfinite(number)) throwBadValue(option, value, "a number > 0");
  return number;
}

Vec3 parseVec3(std::string_view option, std::string_view text) {
  const std::vector<double> v = parseNumberList(option, text, 3, "X,Y,Z");
  return {v[0], v[1], v[2]};
}

// --- the option table: parsing and --help come from the same rows ---

struct OptionSpec {
  std::string group;
  std::string name;       // "--output"
  std::string shortName;  // "-o", or empty
  std::string metavar;    // empty: a flag without a value
  std::string help;       // ends with the default
  void (*apply)(Options& options, std::string_view option, std::string_view value);
};

std::string joinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

template <typename Number>
std::string numberText(Number value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/// "AxB" with A, B whole numbers >= 1 (--size, --tiles, --tile-size).
std::pair<int, int> parsePair(std::string_view option, std::string_view value,
                              std::string_view expected) {
  const std::vector<std::string_view> parts = split(value, 'x');
  int a = 0, b = 0;
  if (parts.size() != 2 || !parseWhole(parts[0], a) || !parseWhole(parts[1], b) || a < 1 || b < 1)
    throwBadValue(option, value, expected);
  return {a, b};
}

DisplayWall& wallOf(Options& o) {
  if (!o.wall) o.wall = DisplayWall{};
  return *o.wall;
}

void requireNonEmpty(std::string_view option, std::string_view value, std::string_view expected) {
  if (value.empty()) throwBadValue(option, value, expected);
}

const std::vector<OptionSpec>& optionTable() {
  static const std::vector<OptionSpec> table = [] {
    const RenderSettings defaults;
    const Options defaultOptions;
    const std::string io = "Input and output";
    const std::string tf = "Transfer function";
    const std::string render = "Rendering";
    const std::string camera = "Camera (default: the whole mesh fills the image)";
    const std::string accuracy = "Density model, progressive frames and the exact reference";
    const std::string wall =
        "Display walls and MPI (under mpirun each rank renders a part of the mesh)";
    return std::vector<OptionSpec>{
        {io, "--output", "-o", "FILE",
         "image to write: PNG, or .pfm for lossless float RGB (required unless --info)",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a file name");
           o.outputPath = value;
         }},
        {io, "--field", "", "NAME",
         "field to render; in VTK files a point or cell array, NAME:magnitude, NAME:N or "
         "NAME:x|y|z picking from a vector array whose NAME alone means its magnitude "
         "(default: the mesh's first field; in VTK files the first point array, else the first "
         "cell array)",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a field name");
           o.fieldName = value;
         }},
        {io, "--cell-data", "", "average|constant",
         "how a VTK cell array becomes the field: the mean of the cells at each point, or "
         "constant per cell (each tet gets points of its own) (default: average)",
         [](Options& o, std::string_view option, std::string_view value) {
           if (value == "average") {
             o.cellData = CellData::Average;
           } else if (value == "constant") {
             o.cellData = CellData::Constant;
           } else {
             throwBadValue(option, value, "average or constant");
           }
         }},
        {io, "--info", "", "",
         "print the mesh's points, cells by type, tets after the split and arrays with their "
         "ranges, render nothing (default: off)",
         [](Options& o, std::string_view, std::string_view) { o.info = true; }},
        {io, "--stats", "", "FILE",
         "write the frame statistics as JSON to FILE, '-' for stdout (default: none)",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a file name or '-'");
           o.statsPath = value;
         }},
        {io, "--settings", "", "FILE",
         "a pbvr-view settings file (JSON): its size, rendering settings, field, range, "
         "transfer function, orbit camera and progressive frames apply where the command line "
         "does not give the option (default: none)",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a file name");
           o.settingsPath = value;
         }},
        {io, "--quiet", "", "", "no summary line on stdout (default: off)",
         [](Options& o, std::string_view, std::string_view) { o.quiet = true; }},
        {io, "--help", "-h", "", "print this help and exit",
         [](Options& o, std::string_view, std::string_view) { o.help = true; }},
        {io, "--version", "", "", "print the version and exit",
         [](Options& o, std::string_view, std::string_view) { o.version = true; }},

        {tf, "--tf", "", "FILE|PRESET",
         "transfer function file, or a preset: " + joinNames(TransferFunction::presetNames()) +
             " (default: " + defaultOptions.transferFunction + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a file or a preset name");
           o.transferFunction = value;
         }},
        {tf, "--opacity", "", "A",
         "peak opacity of a preset's linear ramp, 0..1 (default: " +
             numberText(defaultOptions.maxOpacity) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.maxOpacity = parseFloat(option, value, "a number in [0, 1]");
           o.maxOpacitySet = true;
           if (!(o.maxOpacity >= 0.0f && o.maxOpacity <= 1.0f)) {
             throwBadValue(option, value, "a number in [0, 1]");
           }
         }},
        {tf, "--range", "", "MIN,MAX",
         "scalar range of the transfer function (default: the TF file's range if it has one, "
         "else the field's min,max)",
         [](Options& o, std::string_view option, std::string_view value) {
           constexpr std::string_view kExpected = "MIN,MAX with MIN <= MAX";
           const std::vector<double> bounds = parseNumberList(option, value, 2, kExpected);
           constexpr double kFloatMax = std::numeric_limits<float>::max();
           if (bounds[0] > bounds[1] || std::abs(bounds[0]) > kFloatMax ||
               std::abs(bounds[1]) > kFloatMax) {
             throwBadValue(option, value, kExpected);
           }
           const auto low = static_cast<float>(bounds[0]);
           const auto high = static_cast<float>(bounds[1]);
           o.range = std::pair{low, high};
         }},

        {render, "--particles", "", "N",
         "particle budget p_max; 6000000, 6e6, 6M and 1.5G all work; with --density opacity "
         "a cap on the candidates (default: " +
             numberText(defaults.particleBudget) + ", with --density opacity " +
             numberText(kDefaultOpacityCap) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.particleBudget = parseCount(option, value);
         }},
        {render, "--subpixel", "", "L",
         "subpixel level: L x L subpixels per pixel, 1..16 (default: " +
             numberText(defaults.subpixelLevel) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.subpixelLevel = parseInteger<int>(option, value, "an integer in 1..16");
         }},
        {render, "--classification", "", "post|pre|pixel",
         "where the transfer function is applied: at each particle, at the vertices, or to "
         "each pixel's mean scalar (default: post)",
         [](Options& o, std::string_view option, std::string_view value) {
           if (value == "post") {
             o.settings.classification = Classification::Post;
           } else if (value == "pre") {
             o.settings.classification = Classification::Pre;
           } else if (value == "pixel") {
             o.settings.classification = Classification::Pixel;
           } else {
             throwBadValue(option, value, "post, pre or pixel");
           }
         }},
        {render, "--depth-enhancement", "", "", "darken particles with their depth (default: off)",
         [](Options& o, std::string_view, std::string_view) {
           o.settings.depthEnhancement = true;
         }},
        {render, "--depth-strength", "", "S",
         "depth enhancement strength, 0..1, used with --depth-enhancement (default: " +
             numberText(defaults.depthStrength) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.depthStrength = parseFloat(option, value, "a number in [0, 1]");
         }},
        {render, "--gaussian", "", "", "3x3 Gaussian filter over the image (default: off)",
         [](Options& o, std::string_view, std::string_view) { o.settings.gaussian = true; }},
        {render, "--no-stage-times", "", "",
         "time whole frames only, not each stage: the stats' \"ms\" stays empty, and a GPU "
         "skips the timing events, a few microseconds a frame (default: each stage timed)",
         [](Options& o, std::string_view, std::string_view) { o.settings.stageTimes = false; }},
        {render, "--size", "", "WxH",
         "image size in pixels (default: " + numberText(defaults.width) + "x" +
             numberText(defaults.height) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           constexpr std::string_view kExpected = "WxH, e.g. 512x512";
           const std::vector<std::string_view> parts = split(value, 'x');
           if (parts.size() != 2 || !parseWhole(parts[0], o.settings.width) ||
               !parseWhole(parts[1], o.settings.height)) {
             throwBadValue(option, value, kExpected);
           }
         }},
        {render, "--background", "", "R,G,B",
         "background colour, each channel 0..1 (default: " + numberText(defaults.background.r) +
             "," + numberText(defaults.background.g) + "," + numberText(defaults.background.b) +
             ")",
         [](Options& o, std::string_view option, std::string_view value) {
           constexpr std::string_view kExpected = "R,G,B with each channel in [0, 1]";
           const std::vector<double> rgb = parseNumberList(option, value, 3, kExpected);
           for (const double channel : rgb) {
             if (channel < 0.0 || channel > 1.0) throwBadValue(option, value, kExpected);
           }
           o.settings.background = {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
                                    static_cast<float>(rgb[2]), 1.0f};
         }},
        {render, "--seed", "", "N",
         "frame seed of the random numbers (default: " + numberText(defaults.seed) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.seed = parseInteger<std::uint64_t>(option, value, "a non-negative integer");
         }},
        {render, "--backend", "", "auto|cpu|cuda",
         "backend; auto takes CUDA when a GPU is present, else the CPU (default: auto)",
         [](Options& o, std::string_view option, std::string_view value) {
           try {
             o.backend = parseBackendKind(value);
           } catch (const InvalidArgumentError&) {
             throwBadValue(option, value, "auto, cpu or cuda");
           }
         }},
        {render, "--threads", "", "N",
         "CPU backend worker threads, 0 = every core (default: " + numberText(defaults.threads) +
             ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.threads = parseInteger<int>(option, value, "a non-negative integer");
           if (o.settings.threads < 0) throwBadValue(option, value, "a non-negative integer");
         }},

        {accuracy, "--density", "", "paper|opacity",
         "paper: the seed's p_cell = V/V_grid * p_max, kept with the TF opacity; opacity: the TF "
         "opacity is reached over --unit-distance and the density follows the view, so the "
         "expected image is the volume rendering integral (--particles caps it) (default: opacity, "
         "with the unit distance taken from the mesh)",
         [](Options& o, std::string_view option, std::string_view value) {
           if (value == "paper") {
             o.settings.density = DensityModel::Paper;
           } else if (value == "opacity") {
             o.settings.density = DensityModel::OpacityCorrect;
           } else {
             throwBadValue(option, value, "paper or opacity");
           }
         }},
        {accuracy, "--unit-distance", "", "D",
         "with --density opacity: the world length over which a TF opacity is reached, > 0 "
         "(default: the mesh's diagonal / cbrt(cells), about one cell across, as ParaView's "
         "scalar opacity unit distance)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.settings.unitDistance = parseDouble(option, value, "a number > 0");
           o.unitDistanceSet = true;
           if (!(o.settings.unitDistance > 0.0)) throwBadValue(option, value, "a number > 0");
         }},
        {accuracy, "--frames", "", "N",
         "average N frames with seeds seed, seed+1, ...; with --target-error or --time-budget "
         "at most N (default: frames until the estimated error is 0.01 or 500 ms have passed; "
         "with --target-error or --time-budget alone, at most 100000)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.frames = parseIntegerInRange(option, value, 1, 1000000);
           o.framesSet = true;
         }},
        {accuracy, "--target-error", "", "E",
         "average frames until the estimated RMSE of the mean image (over R, G, B, from each "
         "pixel's variance over the frames; trusted from 4 frames) is below E > 0; the stats "
         "say what stopped the loop (default: 0.01 when none of --frames, --target-error and "
         "--time-budget is given)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.targetError = parsePositive(option, value);
         }},
        {accuracy, "--time-budget", "", "MS",
         "average frames while the next one, at the mean frame time, would end within MS > 0 "
         "milliseconds (at least 2 frames); with "
         "--target-error, whichever comes first (default: 500 when none of --frames, "
         "--target-error and --time-budget is given)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.timeBudgetMs = parsePositive(option, value);
         }},
        {accuracy, "--adaptive", "", "",
         "in the frame loop, after 4 whole frames, render only the rectangle of the image whose "
         "estimated error falls the most for its cost (each pixel averages its own frames; "
         "docs/adaptive.md says when it wins) (default: off)",
         [](Options& o, std::string_view, std::string_view) { o.adaptive = true; }},
        {accuracy, "--reference", "", "",
         "write the exact expected image (emission-absorption integral of the chosen density "
         "model, double precision) for the same mesh, field, TF, camera and size instead of a "
         "PBVR image; post-classification only (default: off)",
         [](Options& o, std::string_view, std::string_view) { o.reference = true; }},
        {accuracy, "--reference-rays", "", "N",
         "with --reference: N x N stratified rays per pixel, 1..64 (default: 4)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.referenceRays = parseIntegerInRange(option, value, 1, 64);
         }},

        {wall, "--tiles", "", "ROWSxCOLS",
         "render a display wall of ROWS x COLS tiles, each written to -o with %d replaced by "
         "its index (row-major from the top left, from 0); under mpirun tile k is composited "
         "and written by rank k % ranks (default: none, one image)",
         [](Options& o, std::string_view option, std::string_view value) {
           const auto [rows, columns] = parsePair(option, value, "ROWSxCOLS, e.g. 2x2");
           wallOf(o).rows = rows;
           wallOf(o).columns = columns;
         }},
        {wall, "--tile-size", "", "WxH",
         "with --tiles: each tile's size in pixels; the wall is COLS*W + (COLS-1)*mullion "
         "wide (default: --size)",
         [](Options& o, std::string_view option, std::string_view value) {
           const auto [width, height] = parsePair(option, value, "WxH, e.g. 960x540");
           wallOf(o).tileWidth = width;
           wallOf(o).tileHeight = height;
         }},
        {wall, "--mullion", "", "M",
         "with --tiles: pixels between neighbouring tiles, hidden behind the bezels (default: 0)",
         [](Options& o, std::string_view option, std::string_view value) {
           wallOf(o).mullion = parseIntegerInRange(option, value, 0, 100000);
         }},
        {wall, "--overview", "", "FILE",
         "with --tiles: also write the whole wall, the tiles in place and the mullions black "
         "(default: none)",
         [](Options& o, std::string_view option, std::string_view value) {
           requireNonEmpty(option, value, "a file name");
           o.overviewPath = value;
         }},
        {wall, "--partition", "", "NAME",
         "under mpirun: how the mesh's cells are cut into the ranks' parts: metis, rcb "
         "(recursive coordinate bisection), contiguous, scattered or random (default: metis "
         "when built with it, else rcb)",
         [](Options& o, std::string_view option, std::string_view value) {
           if (value != "metis" && value != "rcb" && value != "contiguous" &&
               value != "scattered" && value != "random")
             throwBadValue(option, value, "metis, rcb, contiguous, scattered or random");
           o.partition = value;
         }},
        {wall, "--compositing", "", "NAME",
         "under mpirun: auto, dense, sparse, binary-swap, radix-k or icet (ParaView's IceT, "
         "where built with it; docs/mpi.md) (default: auto)",
         [](Options& o, std::string_view option, std::string_view value) {
           if (value != "auto" && value != "dense" && value != "sparse" && value != "binary-swap" &&
               value != "radix-k" && value != "icet")
             throwBadValue(option, value, "auto, dense, sparse, binary-swap, radix-k or icet");
           o.compositing = value;
         }},

        {camera, "--azimuth", "", "DEG",
         "orbit angle about +y, from +z towards +x (default: " +
             numberText(defaultOptions.azimuthDegrees) + ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.azimuthDegrees = parseDouble(option, value, "an angle in degrees");
         }},
        {camera, "--elevation", "", "DEG",
         "orbit angle above the xz-plane (default: " + numberText(defaultOptions.elevationDegrees) +
             ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.elevationDegrees = parseDouble(option, value, "an angle in degrees");
         }},
        {camera, "--distance", "", "D",
         "orbit distance from the target (default: the distance that frames the mesh)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.distance = parseDouble(option, value, "a positive number");
           if (*o.distance <= 0.0) throwBadValue(option, value, "a positive number");
         }},
        {camera, "--eye", "", "X,Y,Z",
         "eye position: a look-at camera instead of the orbit (default: none, orbit)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.eye = parseVec3(option, value);
         }},
        {camera, "--target", "", "X,Y,Z",
         "point looked at (default: the centre of the mesh's bounding box)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.target = parseVec3(option, value);
         }},
        {camera, "--up", "", "X,Y,Z", "up direction, with --eye (default: 0,1,0)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.up = parseVec3(option, value);
         }},
        {camera, "--fov", "", "DEG",
         "vertical field of view in degrees (default: " + numberText(defaultOptions.fovYDegrees) +
             ")",
         [](Options& o, std::string_view option, std::string_view value) {
           o.fovYDegrees = parseDouble(option, value, "an angle in degrees");
         }},
        {camera, "--orthographic", "", "", "orthographic projection (default: perspective)",
         [](Options& o, std::string_view, std::string_view) {
           o.projection = Projection::Orthographic;
         }},
        {camera, "--near", "", "N", "near plane distance (default: just in front of the mesh)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.nearPlane = parseDouble(option, value, "a positive number");
         }},
        {camera, "--far", "", "F", "far plane distance (default: just behind the mesh)",
         [](Options& o, std::string_view option, std::string_view value) {
           o.farPlane = parseDouble(option, value, "a positive number");
         }},
    };
  }();
  return table;
}

bool contains(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The settings file's values, each where the command line did not give its
// option; each one applied counts as given (`seen`), so that the defaults of a
// bare command line (parseOptions) do not replace it. Its time budget drives
// pbvr-view's controller only: here the particle budget is the file's.
void applySettings(Options& o, std::vector<std::string_view>& seen, const tools::ViewSettings& s) {
  const auto take = [&seen](std::string_view name) {
    if (contains(seen, name)) return false;
    seen.push_back(name);
    return true;
  };
  const RenderSettings& r = s.render;
  if (!s.field.empty() && take("--field")) o.fieldName = s.field;
  if (s.range && take("--range")) o.range = s.range;
  if (!contains(seen, "--tf") && !contains(seen, "--opacity")) o.tfDesign = s.tf;
  if (take("--size")) {
    o.settings.width = r.width;
    o.settings.height = r.height;
  }
  if (take("--subpixel")) o.settings.subpixelLevel = r.subpixelLevel;
  if (take("--particles")) o.settings.particleBudget = r.particleBudget;
  if (take("--density")) o.settings.density = r.density;
  if (!s.unitDistanceFromMesh && o.settings.density == DensityModel::OpacityCorrect &&
      take("--unit-distance")) {
    o.settings.unitDistance = r.unitDistance;
    o.unitDistanceSet = true;
  }
  if (take("--seed")) o.settings.seed = r.seed;
  if (take("--classification")) o.settings.classification = r.classification;
  if (take("--background")) o.settings.background = r.background;
  if (take("--depth-enhancement")) o.settings.depthEnhancement = r.depthEnhancement;
  if (take("--depth-strength")) o.settings.depthStrength = r.depthStrength;
  if (take("--gaussian")) o.settings.gaussian = r.gaussian;
  if (!o.eye) {
    if (take("--azimuth")) o.azimuthDegrees = s.camera.azimuthDegrees;
    if (take("--elevation")) o.elevationDegrees = s.camera.elevationDegrees;
    if (take("--fov")) o.fovYDegrees = s.camera.fovYDegrees;
    if (s.camera.distance && take("--distance")) o.distance = s.camera.distance;
    if (s.camera.target && take("--target")) o.target = s.camera.target;
  }
  if (!contains(seen, "--target-error") && !contains(seen, "--time-budget") && !o.reference &&
      take("--frames")) {
    o.frames = s.progressive ? s.progressiveFrames : 1;
    o.framesSet = true;
  }
}

void checkCombinations(const Options& options, const std::vector<std::string_view>& seen,
                       const std::vector<std::string>& positional) {
  if (positional.empty()) throw UsageError("missing the MESH argument (see --help)");
  if (positional.size() > 1) {
    throw UsageError("unexpected argument '"s.append(positional[1]) + "': give one MESH only");
  }
  if (options.outputPath.empty() && !options.info)
    throw UsageError("missing -o/--output FILE (see --help)");
  if (options.eye) {
    for (const std::string_view orbitOption : {"--azimuth", "--elevation", "--distance"}) {
      if (contains(seen, orbitOption)) {
        throw UsageError(std::string(orbitOption) +
                         " places the orbiting camera and cannot be combined with --eye");
      }
    }
  } else if (options.up) {
    throw UsageError("--up needs --eye (the orbiting camera keeps +y up)");
  }
  if (options.unitDistanceSet && options.settings.density != DensityModel::OpacityCorrect)
    throw UsageError("--unit-distance applies to --density opacity");
  if (contains(seen, "--reference-rays") && !options.reference)
    throw UsageError("--reference-rays applies to --reference");
  if (options.reference) {
    if (options.frames > 1) throw UsageError("--frames and --reference exclude each other");
    if (options.adaptive) throw UsageError("--adaptive does not apply to --reference");
    if (options.targetError > 0.0 || options.timeBudgetMs > 0.0)
      throw UsageError("--target-error and --time-budget do not apply to --reference");
    if (!options.statsPath.empty())
      throw UsageError("--stats describes PBVR frames and does not apply to --reference");
    if (options.settings.classification != Classification::Post)
      throw UsageError("--reference integrates post-classification only");
  }
  for (const std::string_view wallOption : {"--tile-size", "--mullion", "--overview"})
    if (contains(seen, wallOption) && !contains(seen, "--tiles"))
      throw UsageError(std::string(wallOption) + " applies to --tiles");
  if (options.wall) {
    const std::size_t at = options.outputPath.find("%d");
    if (options.wall->tiles() > 1 &&
        (at == std::string::npos || options.outputPath.find("%d", at + 2) != std::string::npos))
      throw UsageError("-o needs one %d (the tile's index) for a wall of " +
                       std::to_string(options.wall->tiles()) + " tiles, e.g. -o wall_%d.png");
  }
  try {
    options.settings.validate();
  } catch (const InvalidArgumentError& error) {
    throw UsageError("bad rendering settings: "s + error.what());
  }
}

// --tiles: the rendered image is the whole wall (--tile-size defaults to --size).
void layOutWall(Options& options, const std::vector<std::string_view>& seen) {
  if (!options.wall) return;
  DisplayWall& wall = *options.wall;
  if (wall.tileWidth == 0) {
    wall.tileWidth = options.settings.width;
    wall.tileHeight = options.settings.height;
  } else if (contains(seen, "--size")) {
    throw UsageError(
        "--size and --tile-size exclude each other: with --tiles the image is the wall");
  }
  constexpr std::int64_t kLargest = 1 << 20;
  const std::int64_t width = static_cast<std::int64_t>(wall.columns) * wall.tileWidth +
                             static_cast<std::int64_t>(wall.columns - 1) * wall.mullion;
  const std::int64_t height = static_cast<std::int64_t>(wall.rows) * wall.tileHeight +
                              static_cast<std::int64_t>(wall.rows - 1) * wall.mullion;
  if (width > kLargest || height > kLargest)
    throw UsageError("the wall of " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels is larger than 1048576 on a side");
  options.settings.width = static_cast<int>(width);
  options.settings.height = static_cast<int>(height);
}

// Appends `words` wrapped to kHelpWidth columns, every line indented by `indent`.
// "(default: X" stays on one line, so a default is never split from its label.
void appendWrapped(std::string& text, std::string_view words, std::size_t indent) {
  constexpr std::size_t kHelpWidth = 80;
  std::vector<std::string> chunks;
  for (const std::string_view word : split(words, ' ')) {
    if (!chunks.empty() && chunks.back() == "(default:") {
      chunks.back().append(" ").append(word);
    } else {
      chunks.emplace_back(word);
    }
  }
  std::size_t column = indent;
  for (const std::string& chunk : chunks) {
    if (column > indent && column + 1 + chunk.size() > kHelpWidth) {
      text += "\n" + std::string(indent, ' ');
      column = indent;
    }
    if (column > indent) {
      text += ' ';
      ++column;
    }
    text += chunk;
    column += chunk.size();
  }
  text += '\n';
}

}  // namespace

Options parseOptions(int argc, const char* const* argv) {
  Options options;
  std::vector<std::string_view> seen;
  tools::CommandLine commandLine(/*positionals=*/true);
  for (const OptionSpec& spec : optionTable()) {
    const std::string names = spec.shortName.empty() ? spec.name : spec.shortName + "," + spec.name;
    if (spec.name == "--help" || spec.name == "--version") {
      commandLine.stopFlag(names, spec.name == "--help" ? options.help : options.version);
    } else if (spec.metavar.empty()) {
      commandLine.flag(names, [&options, &seen, &spec] {
        spec.apply(options, spec.name, {});
        seen.push_back(spec.name);
      });
    } else {
      commandLine.option(names, spec.metavar,
                         [&options, &seen, &spec](std::string_view option, std::string_view value) {
                           spec.apply(options, option, value);
                           seen.push_back(spec.name);
                         });
    }
  }
  commandLine.parse(argc, argv);
  if (options.help || options.version) return options;
  if (!options.settingsPath.empty())
    applySettings(options, seen, tools::readViewSettings(options.settingsPath));
  // The defaults a bare command line gets (docs/defaults.md): the
  // opacity-correct model over a unit distance taken from the mesh, and
  // frames until the estimated error is 0.01 or 500 ms have passed. The
  // seed's paper model is --density paper.
  if (!contains(seen, "--density")) options.settings.density = DensityModel::OpacityCorrect;
  options.unitDistanceFromMesh =
      options.settings.density == DensityModel::OpacityCorrect && !options.unitDistanceSet;
  if (!options.reference && !contains(seen, "--frames") && !contains(seen, "--target-error") &&
      !contains(seen, "--time-budget")) {
    options.targetError = kDefaultTargetError;
    options.timeBudgetMs = kDefaultTimeBudgetMs;
  }
  if (options.settings.density == DensityModel::OpacityCorrect && !contains(seen, "--particles"))
    options.settings.particleBudget = kDefaultOpacityCap;
  layOutWall(options, seen);
  checkCombinations(options, seen, commandLine.positionals());
  // A loop that stops on the error or the time: the frame count is its limit.
  if ((options.targetError > 0.0 || options.timeBudgetMs > 0.0) && !options.framesSet)
    options.frames = 100000;
  if (options.adaptive && options.frames == 1)
    throw UsageError(
        "--adaptive refines a frame loop: give --frames N > 1, --target-error or "
        "--time-budget");
  options.meshPath = commandLine.positionals().front();
  return options;
}

std::string helpText() {
  // Labels wider than this get their description on the next line.
  constexpr std::size_t kLabelWidth = 24;
  std::string text =
      "Usage: pbvr-render MESH -o OUT.png [options]\n"
      "\n"
      "Renders a tetrahedral mesh (AVS UCD .inp or pbvr .pbvm; with the VTK adapter\n"
      "also .vtu, .pvtu, legacy .vtk and Exodus II .ex2/.exo/.e, every 3D cell split\n"
      "into tets) with particle-based volume rendering and writes a PNG. Options take\n"
      "their value as '--name VALUE' or '--name=VALUE'. Exit status: 0 success,\n"
      "1 run-time error, 2 usage error.\n";
  std::string_view group;
  for (const OptionSpec& spec : optionTable()) {
    if (spec.group != group) {
      group = spec.group;
      text += "\n" + spec.group + ":\n";
    }
    std::string label = "  " + (spec.shortName.empty() ? "    " : spec.shortName + ", ");
    label += spec.name;
    if (!spec.metavar.empty()) label += " " + spec.metavar;
    text += label;
    const std::size_t indent = kLabelWidth + 4;
    if (label.size() + 2 > indent) {
      text += "\n" + std::string(indent, ' ');
    } else {
      text += std::string(indent - label.size(), ' ');
    }
    appendWrapped(text, spec.help, indent);
  }
  return text;
}

}  // namespace pbvr::cli
