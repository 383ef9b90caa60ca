// pbvr-render: writing the image (or a wall's tiles) and the stats.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "options.hpp"
#include "pbvr/image.hpp"
#include "pbvr/stats.hpp"

namespace pbvr::cli {

/// .pfm keeps the float RGB exactly (for error measurements); anything else
/// is an 8-bit PNG with opaque alpha (RGB is already composited over the
/// background; PNG alpha is not premultiplied, so keeping the coverage would
/// make viewers composite the background a second time).
void writeImage(const std::string& path, Image image);

/// The whole image to -o, or with --tiles each tile to -o's %d and the
/// overview (the image is then the whole wall).
void writeOutput(const Options& options, const Image& image);

/// tools::statsJson to `path` ("-": stdout); `cellsPerRank` as statsJson takes it.
void writeStats(const std::string& path, const FrameStats& stats,
                const std::vector<std::int64_t>& cellsPerRank = {});

/// The one-line summary on stdout, unless --quiet or the stats go to stdout.
void printSummary(const Options& options, const FrameStats& stats, const std::string& extra = {});

}  // namespace pbvr::cli
