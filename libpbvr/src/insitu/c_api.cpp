// pbvr: the C API (pbvr/pbvr.h) over InSituContext (handles and errors:
// c_api_support.hpp).
#include "pbvr/pbvr.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "c_api_support.hpp"
#include "pbvr/image.hpp"
#include "pbvr/insitu.hpp"

namespace {

using pbvr::InSituContext;
using pbvr::capi::guarded;
using pbvr::capi::nameOf;
using pbvr::capi::require;

pbvr::capi::Registry<InSituContext>& registry() {
  static pbvr::capi::Registry<InSituContext> contexts;
  return contexts;
}

template <typename Work>
pbvr_status onContext(pbvr_context ctx, const char* function, Work&& work) {
  return registry().on(ctx, function, std::forward<Work>(work));
}

}  // namespace

extern "C" {

pbvr_status pbvr_context_create(int32_t backend, uint32_t flags, pbvr_context* out) {
  return pbvr_context_create_on_stream(backend, flags, nullptr, out);
}

pbvr_status pbvr_context_create_on_stream(int32_t backend, uint32_t flags, void* cuda_stream,
                                          pbvr_context* out) {
  return guarded(registry().handleMessage(), [&] {
    require(out != nullptr, "pbvr_context_create: out is a null pointer");
    require(backend >= PBVR_BACKEND_AUTO && backend <= PBVR_BACKEND_CUDA,
            "pbvr_context_create: backend " + std::to_string(backend) +
                " is not PBVR_BACKEND_AUTO, _CPU or _CUDA");
    constexpr uint32_t kKnownFlags = PBVR_PROGRESSIVE | PBVR_SNAPSHOT_FIELDS;
    require((flags & ~kKnownFlags) == 0,
            "pbvr_context_create: unknown flags " + std::to_string(flags & ~kKnownFlags));
    static constexpr pbvr::BackendKind kKinds[] = {pbvr::BackendKind::Auto, pbvr::BackendKind::Cpu,
                                                   pbvr::BackendKind::Cuda};
    *out = registry().add(std::make_unique<InSituContext>(
        pbvr::InSituOptions{.backend = kKinds[backend],
                            .progressive = (flags & PBVR_PROGRESSIVE) != 0,
                            .cudaStream = cuda_stream,
                            .snapshotFields = (flags & PBVR_SNAPSHOT_FIELDS) != 0}));
  });
}

pbvr_status pbvr_context_destroy(pbvr_context ctx) {
  if (!registry().remove(ctx)) {
    registry().handleMessage() = registry().missing("pbvr_context_destroy", ctx);
    return PBVR_STATUS_INVALID_HANDLE;
  }
  return PBVR_STATUS_OK;  // the context goes with the last reference
}

const char* pbvr_error_message(pbvr_context ctx) {
  return registry().message(ctx);
}

pbvr_status pbvr_backend_name(pbvr_context ctx, char* name, size_t capacity) {
  return onContext(ctx, "pbvr_backend_name", [&](InSituContext& context) {
    const std::string_view backend = pbvr::backendName(context.backend());
    require(name != nullptr, "name is a null pointer");
    require(capacity > backend.size(), "capacity " + std::to_string(capacity) +
                                           " is too small for \"" + std::string(backend) + "\"");
    std::memcpy(name, backend.data(), backend.size());
    name[backend.size()] = '\0';
  });
}

pbvr_status pbvr_share_mesh(pbvr_context ctx, const pbvr_array* x, const pbvr_array* y,
                            const pbvr_array* z, const pbvr_array* tets, int64_t cell_count) {
  return onContext(ctx, "pbvr_share_mesh", [&](InSituContext& context) {
    const auto [points, cells] = pbvr::capi::meshOf(x, y, z, tets, cell_count);
    context.shareMesh(points, cells);
  });
}

pbvr_status pbvr_share_field(pbvr_context ctx, const char* name, const pbvr_array* values) {
  return onContext(ctx, "pbvr_share_field", [&](InSituContext& context) {
    context.shareField(nameOf(name), pbvr::capi::arrayOf(values, "values", false));
  });
}

pbvr_status pbvr_update_field(pbvr_context ctx, const char* name) {
  return onContext(ctx, "pbvr_update_field",
                   [&](InSituContext& context) { context.updateField(nameOf(name)); });
}

pbvr_status pbvr_select_field(pbvr_context ctx, const char* name) {
  return onContext(ctx, "pbvr_select_field",
                   [&](InSituContext& context) { context.selectField(nameOf(name)); });
}

pbvr_status pbvr_set_image_size(pbvr_context ctx, int32_t width, int32_t height) {
  return onContext(ctx, "pbvr_set_image_size", [&](InSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.width = width;
    settings.height = height;
    context.setSettings(settings);
  });
}

pbvr_status pbvr_set_subpixel_level(pbvr_context ctx, int32_t level) {
  return onContext(ctx, "pbvr_set_subpixel_level", [&](InSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.subpixelLevel = level;
    context.setSettings(settings);
  });
}

pbvr_status pbvr_set_particle_budget(pbvr_context ctx, double particles) {
  return onContext(ctx, "pbvr_set_particle_budget", [&](InSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.particleBudget = pbvr::capi::particleBudgetOf(particles);
    context.setSettings(settings);
  });
}

pbvr_status pbvr_set_seed(pbvr_context ctx, uint64_t seed) {
  return onContext(ctx, "pbvr_set_seed", [&](InSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.seed = seed;
    context.setSettings(settings);
  });
}

pbvr_status pbvr_set_camera(pbvr_context ctx, const double eye[3], const double target[3],
                            const double up[3], double fov_y_degrees) {
  return onContext(ctx, "pbvr_set_camera", [&](InSituContext& context) {
    context.setCamera(pbvr::capi::cameraOf(eye, target, up, fov_y_degrees));
  });
}

pbvr_status pbvr_set_transfer_function(pbvr_context ctx, const float* rgba, int32_t entries,
                                       float range_min, float range_max) {
  return onContext(ctx, "pbvr_set_transfer_function", [&](InSituContext& context) {
    bool fieldRange = false;
    const pbvr::TransferFunction tf =
        pbvr::capi::transferFunctionOf(rgba, entries, range_min, range_max, fieldRange);
    context.setTransferFunction(
        tf, fieldRange ? InSituContext::TfRange::Field : InSituContext::TfRange::Fixed);
  });
}

pbvr_status pbvr_set_time_budget(pbvr_context ctx, double ms_per_frame, double share) {
  return onContext(ctx, "pbvr_set_time_budget", [&](InSituContext& context) {
    context.setTimeBudget({ms_per_frame, share});
  });
}

pbvr_status pbvr_set_target_error(pbvr_context ctx, double target_rmse, double time_budget_ms,
                                  int32_t max_frames) {
  return onContext(ctx, "pbvr_set_target_error", [&](InSituContext& context) {
    context.setStopRule(
        {.targetRmse = target_rmse, .timeBudgetMs = time_budget_ms, .maxFrames = max_frames});
  });
}

pbvr_status pbvr_render(pbvr_context ctx) {
  return onContext(ctx, "pbvr_render", [&](InSituContext& context) { context.render(); });
}

pbvr_status pbvr_render_async(pbvr_context ctx, void* cuda_event) {
  return onContext(ctx, "pbvr_render_async",
                   [&](InSituContext& context) { context.renderAsync(cuda_event); });
}

pbvr_status pbvr_frame_query(pbvr_context ctx) {
  bool ready = true;
  const pbvr_status status = onContext(
      ctx, "pbvr_frame_query", [&](InSituContext& context) { ready = context.frameReady(); });
  return status == PBVR_STATUS_OK && !ready ? PBVR_STATUS_NOT_READY : status;
}

pbvr_status pbvr_frame_wait(pbvr_context ctx) {
  return onContext(ctx, "pbvr_frame_wait", [&](InSituContext& context) { context.waitFrame(); });
}

pbvr_status pbvr_frame_due(pbvr_context ctx, int32_t* due) {
  return onContext(ctx, "pbvr_frame_due", [&](InSituContext& context) {
    require(due != nullptr, "due is a null pointer");
    *due = context.frameDue() ? 1 : 0;
  });
}

pbvr_status pbvr_set_image_on_device(pbvr_context ctx, int32_t on_device) {
  return onContext(ctx, "pbvr_set_image_on_device", [&](InSituContext& context) {
    require(on_device == 0 || on_device == 1, "on_device must be 0 or 1");
    pbvr::RenderSettings settings = context.settings();
    settings.imageMemory = on_device ? pbvr::ImageMemory::Device : pbvr::ImageMemory::Host;
    context.setSettings(settings);
  });
}

pbvr_status pbvr_device_image(pbvr_context ctx, const float** rgba) {
  return onContext(ctx, "pbvr_device_image", [&](InSituContext& context) {
    require(rgba != nullptr, "rgba is a null pointer");
    const pbvr::Rgba* pixels = context.deviceImage();
    require(pixels != nullptr,
            "the last frame's image is not in GPU memory (CUDA backend and "
            "pbvr_set_image_on_device(ctx, 1) first)");
    *rgba = reinterpret_cast<const float*>(pixels);
  });
}

pbvr_status pbvr_image_size(pbvr_context ctx, int32_t* width, int32_t* height) {
  return onContext(ctx, "pbvr_image_size", [&](InSituContext& context) {
    require(width != nullptr && height != nullptr, "width and height must not be null");
    *width = context.image().width;
    *height = context.image().height;
  });
}

pbvr_status pbvr_copy_image(pbvr_context ctx, float* rgba, int64_t capacity) {
  return onContext(ctx, "pbvr_copy_image", [&](InSituContext& context) {
    const pbvr::Image& image = context.image();
    require(context.frameCount() > 0, "no frame was rendered yet");
    const auto floats = static_cast<std::int64_t>(image.pixels.size()) * 4;
    require(rgba != nullptr, "rgba is a null pointer");
    require(capacity >= floats,
            "capacity " + std::to_string(capacity) + " floats; the " + std::to_string(image.width) +
                "x" + std::to_string(image.height) + " image needs " + std::to_string(floats));
    std::memcpy(rgba, image.pixels.data(), static_cast<std::size_t>(floats) * sizeof(float));
  });
}

pbvr_status pbvr_write_png(pbvr_context ctx, const char* path) {
  return onContext(ctx, "pbvr_write_png", [&](InSituContext& context) {
    require(path != nullptr, "path is a null pointer");
    require(context.frameCount() > 0, "no frame was rendered yet");
    pbvr::writePng(path, context.image());
  });
}

pbvr_status pbvr_get_frame_stats(pbvr_context ctx, pbvr_frame_stats* stats) {
  return onContext(ctx, "pbvr_get_frame_stats", [&](InSituContext& context) {
    require(stats != nullptr, "stats is a null pointer");
    const pbvr::FrameStats& s = context.stats();
    *stats = pbvr_frame_stats{};
    stats->cells = s.cells;
    stats->particles_generated = s.particlesGenerated;
    stats->particles_emitted = s.particlesEmitted;
    stats->particles_projected = s.particlesProjected;
    stats->bytes_uploaded = s.bytesUploaded;
    stats->bytes_downloaded = s.bytesDownloaded;
    stats->bytes_converted = s.bytesConverted;
    stats->total_ms = s.totalMs;
    stats->frames_averaged = context.frameCount();
    stats->gpu_ms = s.gpuMs;
    const pbvr::InSituFrameReport& report = context.report();
    stats->particle_budget = report.particleBudget;
    stats->render_ms = report.renderMs;
    stats->solver_ms = report.solverMs;
    stats->interval_ms = report.intervalMs;
    stats->target_ms = report.targetMs;
    stats->share = report.share;
    stats->frame_ms = report.frameMs;
    stats->skipped = report.skipped ? 1 : 0;
    stats->skipped_calls = report.skippedCalls;
    stats->estimated_rmse = s.estimatedRmse;
    stats->stopped_by = s.stoppedBy == "target_error"  ? 1
                        : s.stoppedBy == "time_budget" ? 2
                        : s.stoppedBy == "frames"      ? 3
                                                       : 0;
  });
}

}  // extern "C"
