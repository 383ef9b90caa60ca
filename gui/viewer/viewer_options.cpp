// pbvr-view: command-line parsing.
#include "viewer_options.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "cli_numbers.hpp"
#include "command_line.hpp"
#include "pbvr/error.hpp"
#include "pbvr_gui/tf_editor.hpp"
#include "scene_input.hpp"

namespace pbvr::gui {
namespace {

using tools::throwBadValue;

struct Seen {
  std::vector<std::string> names;
  bool has(const std::string& name) const {
    return std::find(names.begin(), names.end(), name) != names.end();
  }
};

// The TF the options name, as an editable design: a preset is its colour
// map with its linear ramp (as TransferFunction::preset builds it), a file
// its table.
void applyTf(ViewerOptions& o, const Seen& seen) {
  if (!seen.has("--tf") && !seen.has("--opacity")) return;
  const auto& presets = TransferFunction::presetNames();
  const std::string& name = o.input.transferFunction;
  if (std::find(presets.begin(), presets.end(), name) != presets.end()) {
    o.view.tf = tools::TfDesign{};
    o.view.tf.colorMap = name;
    o.view.tf.opacity = {{0.0f, 0.0f}, {1.0f, o.input.maxOpacity}};
    return;
  }
  cli::loadTransferFunction(o.input);  // the CLI's checks and messages
  LoadedTf loaded = loadTfFile(name);
  o.view.tf = std::move(loaded.design);
  if (loaded.range && !seen.has("--range")) o.view.range = loaded.range;
}

}  // namespace

ViewerOptions parseViewerOptions(int argc, const char* const* argv) {
  ViewerOptions o;
  Seen seen;
  std::string settingsPath;
  tools::CommandLine line(/*positionals=*/true);
  const auto value = [&](const std::string& names, const std::string& metavar, auto apply) {
    line.option(names, metavar,
                [&o, &seen, apply, names](std::string_view option, std::string_view text) {
                  apply(option, text);
                  seen.names.push_back(names.substr(names.rfind(',') + 1));
                });
  };
  // Kept apart from the view until the settings file (if any) is read.
  std::optional<int> subpixel, width, height;
  std::optional<std::uint64_t> particles;
  std::optional<DensityModel> density;
  std::optional<double> unitDistance;
  value("--field", "NAME", [&](std::string_view, std::string_view v) { o.input.fieldName = v; });
  value("--cell-data", "average|constant", [&](std::string_view option, std::string_view v) {
    if (v == "average")
      o.input.cellData = cli::CellData::Average;
    else if (v == "constant")
      o.input.cellData = cli::CellData::Constant;
    else
      throwBadValue(option, v, "average or constant");
  });
  value("--tf", "FILE|PRESET",
        [&](std::string_view, std::string_view v) { o.input.transferFunction = v; });
  value("--opacity", "A", [&](std::string_view option, std::string_view v) {
    o.input.maxOpacity = tools::parseFloat(option, v, "a number in [0, 1]");
    o.input.maxOpacitySet = true;
    if (!(o.input.maxOpacity >= 0.0f && o.input.maxOpacity <= 1.0f))
      throwBadValue(option, v, "a number in [0, 1]");
  });
  value("--range", "MIN,MAX", [&](std::string_view option, std::string_view v) {
    const auto r = tools::parseNumberList(option, v, 2, "MIN,MAX with MIN < MAX");
    if (!(r[0] < r[1])) throwBadValue(option, v, "MIN,MAX with MIN < MAX");
    o.input.range = std::pair{static_cast<float>(r[0]), static_cast<float>(r[1])};
  });
  value("--density", "paper|opacity", [&](std::string_view option, std::string_view v) {
    if (v == "paper")
      density = DensityModel::Paper;
    else if (v == "opacity")
      density = DensityModel::OpacityCorrect;
    else
      throwBadValue(option, v, "paper or opacity");
  });
  value("--unit-distance", "D", [&](std::string_view option, std::string_view v) {
    unitDistance = tools::parseDouble(option, v, "a number > 0");
    if (!(*unitDistance > 0.0)) throwBadValue(option, v, "a number > 0");
  });
  value("--particles", "N", [&](std::string_view option, std::string_view v) {
    particles = tools::parseCount(option, v);
  });
  value("--subpixel", "L", [&](std::string_view option, std::string_view v) {
    subpixel = tools::parseIntegerInRange(option, v, 1, 16);
  });
  value("--size", "WxH", [&](std::string_view option, std::string_view v) {
    const auto parts = tools::split(v, 'x');
    int w = 0, h = 0;
    if (parts.size() != 2 || !tools::parseWhole(parts[0], w) || !tools::parseWhole(parts[1], h) ||
        w < 64 || h < 64 || w > 8192 || h > 8192)
      throwBadValue(option, v, "WxH, each 64..8192");
    width = w;
    height = h;
  });
  value("--backend", "auto|cpu|cuda", [&](std::string_view option, std::string_view v) {
    try {
      o.input.backend = parseBackendKind(v);
    } catch (const InvalidArgumentError&) {
      throwBadValue(option, v, "auto, cpu or cuda");
    }
  });
  value("--threads", "N", [&](std::string_view option, std::string_view v) {
    o.threads = tools::parseIntegerInRange(option, v, 0, RenderSettings::kMaxThreads);
  });
  value("--settings", "FILE", [&](std::string_view, std::string_view v) { settingsPath = v; });
  value("--log", "FILE", [&](std::string_view, std::string_view v) { o.logPath = v; });
  value("--screenshot-dir", "DIR",
        [&](std::string_view, std::string_view v) { o.screenshotDir = v; });
  line.stopFlag("-h,--help", o.help);
  line.parse(argc, argv);
  if (o.help) return o;
  if (line.positionals().size() != 1) throw tools::UsageError("give one MESH (see --help)");
  o.input.meshPath = line.positionals().front();

  if (!settingsPath.empty()) o.view = tools::readViewSettings(settingsPath);
  if (!o.input.fieldName.empty()) o.view.field = o.input.fieldName;
  o.input.fieldName = o.view.field;
  if (o.input.range) o.view.range = o.input.range;
  if (density) o.view.render.density = *density;
  if (unitDistance) {
    if (o.view.render.density != DensityModel::OpacityCorrect)
      throw tools::UsageError("--unit-distance applies to --density opacity");
    o.view.render.unitDistance = *unitDistance;
    o.view.unitDistanceFromMesh = false;
  }
  if (particles) o.view.render.particleBudget = *particles;
  if (subpixel) o.view.render.subpixelLevel = *subpixel;
  if (width) {
    o.view.render.width = *width;
    o.view.render.height = *height;
  }
  applyTf(o, seen);
  try {
    o.view.render.validate();
  } catch (const InvalidArgumentError& error) {
    throw tools::UsageError(std::string("bad rendering settings: ") + error.what());
  }
  return o;
}

std::string viewerHelpText() {
  return "Usage: pbvr-view MESH [options]\n"
         "\n"
         "Shows a tetrahedral mesh (every format pbvr-render reads) with particle-based\n"
         "volume rendering in a window, with a panel that tunes the renderer live.\n"
         "F1 in the window lists the keys. Exit status: 0 closed, 1 run-time error,\n"
         "2 usage error.\n"
         "\n"
         "  --field NAME            field to render (default: the mesh's first)\n"
         "  --cell-data average|constant  how a VTK cell array becomes the field\n"
         "  --tf FILE|PRESET        transfer function file or preset (default: rainbow)\n"
         "  --opacity A             peak opacity of a preset's ramp (default: 1)\n"
         "  --range MIN,MAX         scalar range of the TF (default: the field's)\n"
         "  --density paper|opacity density model (default: opacity)\n"
         "  --unit-distance D       opacity model's unit distance (default: from the mesh)\n"
         "  --particles N           particle budget, or the opacity model's cap\n"
         "                          (default: 1000000000)\n"
         "  --subpixel L            subpixel level 1..16 (default: 3)\n"
         "  --size WxH              window size (default: 1280x800)\n"
         "  --backend auto|cpu|cuda backend (default: auto)\n"
         "  --threads N             CPU render threads, 0 = every core but one (default: 0)\n"
         "  --settings FILE         start from a settings file the panel saved (pbvr-render\n"
         "                          --settings renders the same view)\n"
         "  --log FILE              append a JSON line per frame shown and per screenshot\n"
         "  --screenshot-dir DIR    where F12 writes pbvr-view-NNN.png (default: .)\n"
         "  -h, --help              print this help\n";
}

}  // namespace pbvr::gui
