#include "options.hpp"

#include <algorithm>
#include <string_view>

#include "cli_numbers.hpp"
#include "command_line.hpp"
#include "live_window.hpp"

namespace rfa::app {

using pbvr::tools::parseDouble;
using pbvr::tools::parseIntegerInRange;
using pbvr::tools::throwBadValue;
using pbvr::tools::UsageError;

const char* const kHelp =
    "usage: pbvr-rfa --out DIR [options]\n"
    "\n"
    "Simulates radio-frequency ablation of liver tissue (a needle electrode beside a\n"
    "blood vessel; P1 finite elements: potential, Joule heating, Pennes bioheat,\n"
    "Arrhenius damage) and renders it in-situ with pbvr while it runs. Writes into DIR:\n"
    "death_NNNN.png and temperature_NNNN.png (the frames), final.vtu (the last fields,\n"
    "for ParaView), history.csv and history.svg (lesion volume and maximum temperature\n"
    "over time) and summary.json.\n"
    "\n"
    "  --out DIR            output folder (created; required)\n"
    "  --tets N             mesh size for gmsh, tets (default 55000 with a GPU, 30000 without)\n"
    "  --mesh FILE          a mesh written by --save-mesh instead of meshing with gmsh\n"
    "  --save-mesh FILE     write the mesh (.pbvm with the boundary tags) and go on\n"
    "  --duration S         treatment time in seconds (default 360)\n"
    "  --voltage V          electrode voltage (default 20)\n"
    "  --time-step S        implicit Euler step in seconds (default 1)\n"
    "  --every K            render every K steps, and the last (default 10)\n"
    "  --fields LIST        death,temperature (default), death or temperature\n"
    "  --size WxH           image size (default 800x600)\n"
    "  --gpu-budget SHARE   the renderer's share of the wall time, in (0, 1) (default: none)\n"
    "  --solver PATH        auto (default: the GPU when present), cpu or gpu;\n"
    "                       pbvr renders on the same device\n"
    "  --gui                pbvr-view's window beside the run (the first of --fields), with\n"
    "                       pause, resume, single step and the render interval on its panel;\n"
    "                       the run goes on when it is closed, and pbvr-rfa exits once both\n"
    "                       are done\n"
    "  --help, --version\n";

Options parseOptions(int argc, const char* const* argv) {
  Options o;
  pbvr::tools::CommandLine cli(false);
  cli.stopFlag("-h,--help", o.help);
  cli.stopFlag("--version", o.version);
  cli.option("--out", "DIR", [&](std::string_view, std::string_view v) { o.outDir = v; });
  cli.option("--mesh", "FILE", [&](std::string_view, std::string_view v) { o.meshPath = v; });
  cli.option("--save-mesh", "FILE",
             [&](std::string_view, std::string_view v) { o.saveMeshPath = v; });
  cli.option("--tets", "N", [&](std::string_view option, std::string_view v) {
    o.tets = parseIntegerInRange(option, v, 1000, 100'000'000);
  });
  const auto positive = [](std::string_view option, std::string_view v) {
    const double value = parseDouble(option, v, "a number > 0");
    if (!(value > 0.0)) throwBadValue(option, v, "a number > 0");
    return value;
  };
  cli.option("--duration", "S", [&](std::string_view option, std::string_view v) {
    o.treatment.duration = positive(option, v);
  });
  cli.option("--voltage", "V", [&](std::string_view option, std::string_view v) {
    o.treatment.voltage = positive(option, v);
  });
  cli.option("--time-step", "S", [&](std::string_view option, std::string_view v) {
    o.treatment.timeStep = positive(option, v);
  });
  cli.option("--every", "K", [&](std::string_view option, std::string_view v) {
    o.every = parseIntegerInRange(option, v, 1, 1'000'000);
  });
  cli.option("--fields", "LIST", [&](std::string_view option, std::string_view v) {
    const std::string_view expected = "death,temperature, death or temperature";
    o.view.fields.clear();
    for (const std::string_view part : pbvr::tools::split(v, ',')) {
      const auto& names = viewableFields();
      if (std::find(names.begin(), names.end(), part) == names.end() ||
          std::find(o.view.fields.begin(), o.view.fields.end(), part) != o.view.fields.end())
        throwBadValue(option, v, expected);
      o.view.fields.emplace_back(part);
    }
  });
  cli.option("--size", "WxH", [&](std::string_view option, std::string_view v) {
    const auto parts = pbvr::tools::split(v, 'x');
    if (parts.size() != 2 || !pbvr::tools::parseWhole(parts[0], o.view.width) ||
        !pbvr::tools::parseWhole(parts[1], o.view.height) || o.view.width < 1 ||
        o.view.height < 1 || o.view.width > 16384 || o.view.height > 16384)
      throwBadValue(option, v, "WxH, each in 1..16384");
  });
  cli.option("--gpu-budget", "SHARE", [&](std::string_view option, std::string_view v) {
    o.view.gpuShare = parseDouble(option, v, "a share in (0, 1)");
    if (!(o.view.gpuShare > 0.0 && o.view.gpuShare < 1.0))
      throwBadValue(option, v, "a share in (0, 1)");
  });
  cli.option("--solver", "PATH", [&](std::string_view option, std::string_view v) {
    if (v == "auto") {
      o.path = SolverPath::Auto;
    } else if (v == "cpu") {
      o.path = SolverPath::Cpu;
    } else if (v == "gpu") {
      o.path = SolverPath::Gpu;
    } else {
      throwBadValue(option, v, "auto, cpu or gpu");
    }
  });
  cli.flag("--gui", [&] { o.gui = true; });
  cli.parse(argc, argv);
  if (o.help || o.version) return o;
  if (o.outDir.empty()) throw UsageError("--out DIR is required (see --help)");
  if (!o.meshPath.empty() && o.tets)
    throw UsageError("--tets sizes a gmsh mesh; --mesh reads one: give one of them");
  if (o.gui && !liveWindowAvailable())
    throw UsageError("--gui: this pbvr-rfa was built without the GUI (PBVR_WITH_GUI)");
  if (o.treatment.timeStep > o.treatment.duration)
    throw UsageError("--time-step is longer than --duration");
  return o;
}

}  // namespace rfa::app
