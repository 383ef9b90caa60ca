// bench_vtk_peers: command-line parsing.
#include "options.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>
#include <system_error>

#include "cli_text.hpp"

namespace pbvr::peers {

namespace {

using namespace std::string_literals;
using tools::parseWhole;
using tools::split;

[[noreturn]] void throwBadValue(std::string_view option, std::string_view value,
                                std::string_view expected) {
  throw UsageError("bad value '"s.append(value) + "' for " + std::string(option) + ": expected " +
                   std::string(expected));
}

// Walks the arguments; every option takes its value(s) from the words after it.
class ArgumentReader {
 public:
  ArgumentReader(int argc, const char* const* argv) : args_(argv + 1, argv + argc) {}

  bool done() const { return next_ >= args_.size(); }
  std::string_view option() { return args_[next_++]; }

  std::string_view word(std::string_view option, std::string_view metavar) {
    if (done()) throw UsageError(std::string(option) + " needs a value: " + std::string(metavar));
    return args_[next_++];
  }

  double number(std::string_view option, std::string_view expected) {
    const std::string_view text = word(option, expected);
    double value = 0.0;
    if (!parseWhole(text, value) || !std::isfinite(value)) throwBadValue(option, text, expected);
    return value;
  }

  double positive(std::string_view option) {
    const double value = number(option, "a positive number");
    if (!(value > 0.0)) throwBadValue(option, std::to_string(value), "a positive number");
    return value;
  }

  // `count` numbers, as separate words (--range 0 1) or as one comma-separated
  // word, as pbvr-render writes them (--range 0,1).
  std::vector<double> numbers(std::string_view option, std::size_t count,
                              std::string_view expected) {
    std::vector<std::string_view> parts;
    const std::string_view first = word(option, expected);
    if (first.find(',') != std::string_view::npos) {
      parts = split(first, ',');
    } else {
      parts.push_back(first);
      while (parts.size() < count) parts.push_back(word(option, expected));
    }
    if (parts.size() != count) throwBadValue(option, first, expected);
    std::vector<double> values;
    for (const std::string_view part : parts) {
      double value = 0.0;
      if (!parseWhole(part, value) || !std::isfinite(value)) throwBadValue(option, part, expected);
      values.push_back(value);
    }
    return values;
  }

 private:
  std::vector<std::string_view> args_;
  std::size_t next_ = 0;
};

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
  ArgumentReader args(argc, argv);
  while (!args.done()) {
    const std::string_view option = args.option();
    if (option == "--help" || option == "-h") {
      o.help = true;
      return o;
    } else if (option == "--mesh") {
      o.meshPath = args.word(option, "FILE");
    } else if (option == "--field") {
      o.fieldName = args.word(option, "NAME");
    } else if (option == "--tf") {
      o.transferFunction = args.word(option, "PRESET|FILE");
    } else if (option == "--opacity") {
      const double value = args.number(option, "a number in [0, 1]");
      if (!(value >= 0.0 && value <= 1.0))
        throwBadValue(option, std::to_string(value), "a number in [0, 1]");
      o.maxOpacity = static_cast<float>(value);
      o.maxOpacitySet = true;
    } else if (option == "--range") {
      const std::vector<double> v = args.numbers(option, 2, "MIN MAX");
      o.range = std::pair{toFloat(option, v[0]), toFloat(option, v[1])};
    } else if (option == "--unit-distance") {
      o.unitDistance = args.positive(option);
      o.unitDistanceSet = true;
    } else if (option == "--unit-distance-diagonal") {
      o.unitDistanceOfDiagonal = args.positive(option);
    } else if (option == "--size") {
      parseSize(option, args.word(option, "WxH"), o);
    } else if (option == "--azimuth") {
      o.azimuthDegrees = args.number(option, "an angle in degrees");
    } else if (option == "--elevation") {
      o.elevationDegrees = args.number(option, "an angle in degrees");
    } else if (option == "--fov") {
      o.fovYDegrees = args.number(option, "an angle in degrees");
      if (!(o.fovYDegrees > 0.0 && o.fovYDegrees < 180.0))
        throwBadValue(option, std::to_string(o.fovYDegrees), "an angle in (0, 180)");
    } else if (option == "--background") {
      constexpr std::string_view kExpected = "R G B with each channel in [0, 1]";
      const std::vector<double> rgb = args.numbers(option, 3, kExpected);
      for (const double channel : rgb) {
        if (!(channel >= 0.0 && channel <= 1.0))
          throwBadValue(option, std::to_string(channel), kExpected);
      }
      o.background = {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
                      static_cast<float>(rgb[2]), 1.0f};
    } else if (option == "--mapper") {
      o.mappers = parseMappers(option, args.word(option, "pt|zsweep|raycast|all"));
    } else if (option == "--integrator") {
      const std::string_view value = args.word(option, "partial|preintegration|linear|default");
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
    } else if (option == "--opacity-input") {
      const std::string_view value = args.word(option, "matched|raw");
      if (value == "matched") {
        o.opacityInput = OpacityInput::Matched;
      } else if (value == "raw") {
        o.opacityInput = OpacityInput::Raw;
      } else {
        throwBadValue(option, value, "matched or raw");
      }
    } else if (option == "--frames") {
      const std::string_view value = args.word(option, "N");
      if (!parseWhole(value, o.frames) || o.frames < 1)
        throwBadValue(option, value, "a whole number >= 1");
    } else if (option == "--out-prefix") {
      o.outPrefix = args.word(option, "PATH");
    } else if (option == "--reference") {
      o.referencePath = args.word(option, "REF.pfm");
    } else if (option == "--csv") {
      o.csvPath = args.word(option, "FILE");
    } else {
      throw UsageError("unknown option '"s.append(option) + "' (see --help)");
    }
  }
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
