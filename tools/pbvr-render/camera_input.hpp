// pbvr-render: the camera the command line asks for, around the mesh's bounds.
#pragma once

#include "options.hpp"
#include "pbvr/camera.hpp"

namespace pbvr::cli {

/// The orbit (or --eye look-at) camera over `bounds`, the whole mesh's.
/// The camera comes from the command line alone (the mesh only adds its
/// bounds), so whatever the library rejects in it is a UsageError.
Camera makeCamera(const Options& options, const Bounds& bounds);

}  // namespace pbvr::cli
