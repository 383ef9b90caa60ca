// bench_vtk_peers: command-line parsing.
#include "options.hpp"

#include <cmath>
#include <limits>
#include <string_view>

#include "cli_numbers.hpp"
#include "cli_text.hpp"
#include "command_line.hpp"

namespace pbvr::peers {

namespace {

using tools::parseWhole;
using tools::split;
using tools::throwBadValue;

double number(std::string_view option, std::string_view text, std::string_view expected) {
  return tools::parseDouble(option, text, expected);
}

double positive(std::string_view option, std::string_view text) {
  const double value = number(option, text, "a positive number");
  if (!(value > 0.0)) throwBadValue(option, std::to_string(value), "a positive number");
  return value;
}

// `count` numbers, as separate words (--range 0 1) or as one comma-separated
// word, as pbvr-render writes them (--range 0,1).
std::vector<double> numbers(std::string_view option, const std::vector<std::string>& words,
                            std::size_t count, std::string_view expected) {
  const std::string& first = words.front();
  std::vector<std::string_view> parts;
  if (first.find(',') != std::string::npos) {
    parts = split(first, ',');
    if (parts.size() != count) throwBadValue(option, first, expected);
  } else {
    if (words.size() < count)
      throw UsageError(std::string(option) + " needs a value: " + std::string(expected));
    parts.assign(words.begin(), words.end());
  }
  std::vector<double> values;
  for (const std::string_view part : parts) {
    double value = 0.0;
    if (!parseWhole(part, value) || !std::isfinite(value)) throwBadValue(option, part, expected);
    values.push_back(value);
  }
  // A comma list is one word: the words after it are no values.
  if (first.find(',') != std::string::npos && words.size() > 1)
    throw UsageError("unknown option '" + words[1] + "' (see --help)");
  return values;
}

float toFloat(std::string_view option, double value) {
  if (std::abs(value) > std::numeric_limits<float>::max())
    throwBadValue(option, std::to_string(value), "a number that fits a float");
  return static_cast<float>(value);
}

std::vector<MapperKind> parseMappers(std::string_view option, std::string_view value) {
  constexpr std::string_view kExpected = "pt, zsweep, raycast, all or a comma list of them";
  if (value == "all")
    return {MapperKind::ProjectedTetrahedra, MapperKind::ZSweep, MapperKind::RayCast};
  std::vector<MapperKind> mappers;
  for (const std::string_view name : split(value, ',')) {
    if (name == "pt") {
      mappers.push_back(MapperKind::ProjectedTetrahedra);
    } else if (name == "zsweep") {
      mappers.push_back(MapperKind::ZSweep);
    } else if (name == "raycast") {
      mappers.push_back(MapperKind::RayCast);
    } else {
      throwBadValue(option, value, kExpected);
    }
  }
  return mappers;
}

void parseSize(std::string_view option, std::string_view value, Options& options) {
  const std::vector<std::string_view> parts = split(value, 'x');
  if (parts.size() != 2 || !parseWhole(parts[0], options.width) ||
      !parseWhole(parts[1], options.height) || options.width <= 0 || options.height <= 0 ||
      options.width > 16384 || options.height > 16384) {
    throwBadValue(option, value, "WxH with each side in 1..16384, e.g. 512x512");
  }
}

void checkCombinations(const Options& options) {
  if (options.meshPath.empty()) throw UsageError("missing --mesh FILE (see --help)");
  if (options.range && !(options.range->first <= options.range->second))
    throw UsageError("--range needs MIN <= MAX");
  if (options.unitDistanceOfDiagonal && options.unitDistanceSet)
    throw UsageError("--unit-distance and --unit-distance-diagonal exclude each other");
}

}  // namespace

const char* mapperName(MapperKind mapper) {
  switch (mapper) {
    case MapperKind::ProjectedTetrahedra:
      return "pt";
    case MapperKind::ZSweep:
      return "zsweep";
    case MapperKind::RayCast:
      return "raycast";
  }
  return "?";
}

const char* integratorName(IntegratorKind integrator) {
  switch (integrator) {
    case IntegratorKind::PartialPreIntegration:
      return "vtkUnstructuredGridPartialPreIntegration";
    case IntegratorKind::PreIntegration:
      return "vtkUnstructuredGridPreIntegration";
    case IntegratorKind::Linear:
      return "vtkUnstructuredGridLinearRayIntegrator";
    case IntegratorKind::VtkDefault:
      return "the mapper's own choice";
  }
  return "?";
}

Options parseOptions(int argc, const char* const* argv) {
  Options o;
  tools::CommandLine commandLine(/*positionals=*/false);
  using Value = std::string_view;
  commandLine.stopFlag("-h,--help", o.help);
  commandLine.option("--mesh", "FILE", [&](Value, Value value) { o.meshPath = value; });
  commandLine.option("--field", "NAME", [&](Value, Value value) { o.fieldName = value; });
  commandLine.option("--tf", "PRESET|FILE",
                     [&](Value, Value value) { o.transferFunction = value; });
  commandLine.option("--opacity", "a number in [0, 1]", [&](Value option, Value text) {
    const double value = number(option, text, "a number in [0, 1]");
    if (!(value >= 0.0 && value <= 1.0))
      throwBadValue(option, std::to_string(value), "a number in [0, 1]");
    o.maxOpacity = static_cast<float>(value);
    o.maxOpacitySet = true;
  });
  commandLine.words("--range", "MIN MAX", 1, 2, [&](Value option, const auto& words) {
    const std::vector<double> v = numbers(option, words, 2, "MIN MAX");
    o.range = std::pair{toFloat(option, v[0]), toFloat(option, v[1])};
  });
  commandLine.option("--unit-distance", "a positive number", [&](Value option, Value text) {
    o.unitDistance = positive(option, text);
    o.unitDistanceSet = true;
  });
  commandLine.option(
      "--unit-distance-diagonal", "a positive number",
      [&](Value option, Value text) { o.unitDistanceOfDiagonal = positive(option, text); });
  commandLine.option("--size", "WxH",
                     [&](Value option, Value text) { parseSize(option, text, o); });
  commandLine.option("--azimuth", "an angle in degrees", [&](Value option, Value text) {
    o.azimuthDegrees = number(option, text, "an angle in degrees");
  });
  commandLine.option("--elevation", "an angle in degrees", [&](Value option, Value text) {
    o.elevationDegrees = number(option, text, "an angle in degrees");
  });
  commandLine.option("--fov", "an angle in degrees", [&](Value option, Value text) {
    o.fovYDegrees = number(option, text, "an angle in degrees");
    if (!(o.fovYDegrees > 0.0 && o.fovYDegrees < 180.0))
      throwBadValue(option, std::to_string(o.fovYDegrees), "an angle in (0, 180)");
  });
  constexpr std::string_view kRgb = "R G B with each channel in [0, 1]";
  commandLine.words("--background", std::string(kRgb), 1, 3, [&](Value option, const auto& words) {
    const std::vector<double> rgb = numbers(option, words, 3, kRgb);
    for (const double channel : rgb) {
      if (!(channel >= 0.0 && channel <= 1.0)) throwBadValue(option, std::to_string(channel), kRgb);
    }
    o.background = {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
                    static_cast<float>(rgb[2]), 1.0f};
  });
  commandLine.option("--mapper", "pt|zsweep|raycast|all",
                     [&](Value option, Value value) { o.mappers = parseMappers(option, value); });
  commandLine.option("--integrator", "partial|preintegration|linear|default",
                     [&](Value option, Value value) {
                       if (value == "partial") {
                         o.integrator = IntegratorKind::PartialPreIntegration;
                       } else if (value == "preintegration") {
                         o.integrator = IntegratorKind::PreIntegration;
                       } else if (value == "linear") {
                         o.integrator = IntegratorKind::Linear;
                       } else if (value == "default") {
                         o.integrator = IntegratorKind::VtkDefault;
                       } else {
                         throwBadValue(option, value, "partial, preintegration, linear or default");
                       }
                     });
  commandLine.option("--opacity-input", "matched|raw", [&](Value option, Value value) {
    if (value == "matched") {
      o.opacityInput = OpacityInput::Matched;
    } else if (value == "raw") {
      o.opacityInput = OpacityInput::Raw;
    } else {
      throwBadValue(option, value, "matched or raw");
    }
  });
  commandLine.option("--frames", "N", [&](Value option, Value value) {
    if (!parseWhole(value, o.frames) || o.frames < 1)
      throwBadValue(option, value, "a whole number >= 1");
  });
  commandLine.option("--out-prefix", "PATH", [&](Value, Value value) { o.outPrefix = value; });
  commandLine.option("--reference", "REF.pfm",
                     [&](Value, Value value) { o.referencePath = value; });
  commandLine.option("--csv", "FILE", [&](Value, Value value) { o.csvPath = value; });
  commandLine.parse(argc, argv);
  if (o.help) return o;
  checkCombinations(o);
  return o;
}

std::string helpText() {
  return R"(Usage: bench_vtk_peers --mesh FILE.vtu|.vtk [options]

Renders pbvr's scene (camera, TF, unit distance) with VTK's unstructured-grid
volume mappers, times them and writes their images losslessly (PFM) and as PNG.
Exit status: 0 success, 1 run-time error, 2 usage error.

Scene (defaults as pbvr-render):
  --mesh FILE              VTK XML (.vtu) or legacy (.vtk) unstructured grid (required)
  --field NAME             point scalar field (default: the active scalars, else the first)
  --tf PRESET|FILE         TF preset (grayscale, rainbow, cool-warm, hot, viridis) or file
                           (default: rainbow)
  --opacity A              peak opacity of a preset's ramp, 0..1 (default: 1)
  --range MIN MAX          TF scalar range (default: the TF file's, else the field's min..max)
  --unit-distance D        world length over which a TF opacity is reached (default: 1)
  --unit-distance-diagonal F
                           unit distance = F * the bounding-box diagonal (default: off)
  --size WxH               image size (default: 512x512)
  --azimuth DEG            orbit angle about +y, from +z towards +x (default: 0)
  --elevation DEG          orbit angle above the xz-plane (default: 0)
  --fov DEG                vertical field of view (default: 30)
  --background R G B       background colour, each 0..1 (default: 0 0 0)

VTK:
  --mapper M               pt, zsweep, raycast, all or a comma list (default: all)
  --integrator I           ZSweep and ray cast: partial (partial pre-integration),
                           preintegration, linear, or default (VTK chooses; 9.1 takes
                           preintegration) (default: partial)
  --opacity-input matched|raw
                           matched: VTK gets -ln(1 - alpha), so it integrates pbvr's
                           opacity-correct extinction; raw: VTK gets alpha itself
                           (default: matched)

Timing and output:
  --frames N               timed frames per mapper after the warm-up (default: 5)
  --out-prefix PATH        write PATH_<mapper>.pfm and .png (default: the mesh's stem)
  --reference REF.pfm      print RMSE, PSNR, max abs and bias against this image
  --csv FILE               append the CSV lines to FILE (a header when it is new)
  -h, --help               print this help
)";
}

}  // namespace pbvr::peers
