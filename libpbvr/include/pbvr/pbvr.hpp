// pbvr: everything of the C++ API in one include.
#pragma once

#include "pbvr/camera.hpp"
#include "pbvr/config.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/io.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/reference.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/stats.hpp"
#include "pbvr/transfer_function.hpp"
