// pbvr-render: writing the image (or a wall's tiles) and the stats.
#include "image_output.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

#include "display_wall.hpp"
#include "pbvr/error.hpp"
#include "stats_json.hpp"

namespace pbvr::cli {
namespace {

bool hasPfmSuffix(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".pfm") == 0;
}

}  // namespace

void writeImage(const std::string& path, Image image) {
  if (hasPfmSuffix(path)) {
    writePfm(path, image);
    return;
  }
  for (Rgba& pixel : image.pixels) pixel.a = 1.0f;
  writePng(path, image);
}

void writeOutput(const Options& options, const Image& image) {
  if (!options.wall) {
    writeImage(options.outputPath, image);
    return;
  }
  std::vector<Image> tiles;
  for (int t = 0; t < options.wall->tiles(); ++t) {
    tiles.push_back(cropImage(image, options.wall->tile(t)));
    writeImage(tilePath(options.outputPath, t), tiles.back());
  }
  if (!options.overviewPath.empty())
    writeImage(options.overviewPath, wallOverview(*options.wall, tiles));
}

void writeStats(const std::string& path, const FrameStats& stats,
                const std::vector<std::int64_t>& cellsPerRank) {
  if (path == "-") {
    std::cout << tools::statsJson(stats, cellsPerRank) << '\n';
    return;
  }
  std::ofstream file(path);
  file << tools::statsJson(stats, cellsPerRank) << '\n';
  if (!file) throw FileError("cannot write the stats file " + path);
}

void printSummary(const Options& options, const FrameStats& s, const std::string& extra) {
  // The summary would corrupt JSON that goes to stdout, so it yields to it.
  if (options.quiet || options.statsPath == "-") return;
  const std::string target = options.wall ? std::to_string(options.wall->tiles()) + " tile" +
                                                (options.wall->tiles() == 1 ? " " : "s ") +
                                                options.outputPath
                                          : options.outputPath;
  std::printf(
      "pbvr-render: %s (%s)%s, %lld cells, %llu particles (%llu emitted), %d frame%s, %.1f ms "
      "-> %s\n",
      s.backend.c_str(), s.device.c_str(), extra.c_str(), static_cast<long long>(s.cells),
      static_cast<unsigned long long>(s.particlesGenerated),
      static_cast<unsigned long long>(s.particlesEmitted), s.framesAccumulated,
      s.framesAccumulated == 1 ? "" : "s", s.totalMs, target.c_str());
}

}  // namespace pbvr::cli
