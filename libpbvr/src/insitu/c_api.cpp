// pbvr: the C API (pbvr/pbvr.h) over InSituContext.
//
// Handles are numbers from a counter that never repeats, looked up in a
// registry: a destroyed or made-up handle is found missing, never
// dereferenced. Every entry point catches everything: no exception crosses
// into C or Fortran.
#include "pbvr/pbvr.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <unordered_map>

#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/insitu.hpp"

namespace {

using pbvr::InSituContext;

struct Box {
  std::unique_ptr<InSituContext> context;
  std::string message;
};

std::mutex gRegistryMutex;
std::unordered_map<pbvr_context, std::shared_ptr<Box>> gRegistry;
pbvr_context gNextHandle = 1;
// Messages about calls whose handle is not a live context.
thread_local std::string tHandleMessage;

std::shared_ptr<Box> find(pbvr_context ctx) {
  std::lock_guard<std::mutex> lock(gRegistryMutex);
  const auto it = gRegistry.find(ctx);
  return it == gRegistry.end() ? nullptr : it->second;
}

// Maps the library's errors (and anything else) to a status and a message.
template <typename Work>
pbvr_status guarded(std::string& message, Work&& work) {
  try {
    work();
    message.clear();
    return PBVR_STATUS_OK;
  } catch (const pbvr::InvalidMeshError& e) {
    message = e.what();
    return PBVR_STATUS_INVALID_MESH;
  } catch (const pbvr::InvalidArgumentError& e) {
    message = e.what();
    return PBVR_STATUS_INVALID_ARGUMENT;
  } catch (const pbvr::BackendUnavailableError& e) {
    message = e.what();
    return PBVR_STATUS_BACKEND_UNAVAILABLE;
  } catch (const pbvr::OutOfMemoryError& e) {
    message = e.what();
    return PBVR_STATUS_OUT_OF_MEMORY;
  } catch (const pbvr::FileError& e) {
    message = e.what();
    return PBVR_STATUS_FILE_ERROR;
  } catch (const pbvr::UnsupportedError& e) {
    message = e.what();
    return PBVR_STATUS_UNSUPPORTED;
  } catch (const pbvr::CudaError& e) {
    message = e.what();
    return PBVR_STATUS_BACKEND_ERROR;
  } catch (const std::bad_alloc&) {
    message = "out of host memory";
    return PBVR_STATUS_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    message = std::string("internal error: ") + e.what();
    return PBVR_STATUS_INTERNAL_ERROR;
  } catch (...) {
    message = "internal error: an unknown exception";
    return PBVR_STATUS_INTERNAL_ERROR;
  }
}

// Runs work(context) on a live context, recording its message there.
template <typename Work>
pbvr_status onContext(pbvr_context ctx, const char* function, Work&& work) {
  const std::shared_ptr<Box> box = find(ctx);
  if (!box) {
    tHandleMessage = std::string(function) + ": context " + std::to_string(ctx) +
                     " is not a live context (never created, or destroyed)";
    return PBVR_STATUS_INVALID_HANDLE;
  }
  const pbvr_status status = guarded(box->message, [&] { work(*box->context); });
  if (status != PBVR_STATUS_OK) box->message = std::string(function) + ": " + box->message;
  return status;
}

void require(bool condition, const std::string& what) {
  if (!condition) throw pbvr::InvalidArgumentError(what);
}

pbvr::ArrayView arrayOf(const pbvr_array* array, const char* name, bool indices) {
  require(array != nullptr, std::string(name) + " is a null pointer");
  if (indices)
    require(array->type == PBVR_TYPE_INT32 || array->type == PBVR_TYPE_INT64,
            std::string(name) + ": the type must be PBVR_TYPE_INT32 or PBVR_TYPE_INT64");
  else
    require(array->type == PBVR_TYPE_FLOAT32 || array->type == PBVR_TYPE_FLOAT64,
            std::string(name) + ": the type must be PBVR_TYPE_FLOAT32 or PBVR_TYPE_FLOAT64");
  require(array->count >= 0, std::string(name) + ": negative count");
  require(array->stride_bytes >= 0, std::string(name) + ": negative stride");
  require(array->count == 0 || array->data != nullptr, std::string(name) + ": null data");
  static constexpr pbvr::ValueType kTypes[] = {pbvr::ValueType::Float32, pbvr::ValueType::Float64,
                                               pbvr::ValueType::Int32, pbvr::ValueType::Int64};
  const pbvr::ValueType type = kTypes[array->type];
  require(array->stride_bytes == 0 || array->stride_bytes >= pbvr::valueTypeSize(type),
          std::string(name) + ": the stride is smaller than an element");
  return {array->data, type, array->count, array->stride_bytes};
}

std::string nameOf(const char* name) {
  require(name != nullptr, "the field name is a null pointer");
  return name;
}

}  // namespace

extern "C" {

pbvr_status pbvr_context_create(int32_t backend, uint32_t flags, pbvr_context* out) {
  return pbvr_context_create_on_stream(backend, flags, nullptr, out);
}

pbvr_status pbvr_context_create_on_stream(int32_t backend, uint32_t flags, void* cuda_stream,
                                          pbvr_context* out) {
  return guarded(tHandleMessage, [&] {
    require(out != nullptr, "pbvr_context_create: out is a null pointer");
    require(backend >= PBVR_BACKEND_AUTO && backend <= PBVR_BACKEND_CUDA,
            "pbvr_context_create: backend " + std::to_string(backend) +
                " is not PBVR_BACKEND_AUTO, _CPU or _CUDA");
    constexpr uint32_t kKnownFlags = PBVR_PROGRESSIVE | PBVR_SNAPSHOT_FIELDS;
    require((flags & ~kKnownFlags) == 0,
            "pbvr_context_create: unknown flags " + std::to_string(flags & ~kKnownFlags));
    static constexpr pbvr::BackendKind kKinds[] = {pbvr::BackendKind::Auto, pbvr::BackendKind::Cpu,
                                                   pbvr::BackendKind::Cuda};
    auto box = std::make_shared<Box>();
    box->context = std::make_unique<InSituContext>(
        pbvr::InSituOptions{.backend = kKinds[backend],
                            .progressive = (flags & PBVR_PROGRESSIVE) != 0,
                            .cudaStream = cuda_stream,
                            .snapshotFields = (flags & PBVR_SNAPSHOT_FIELDS) != 0});
    std::lock_guard<std::mutex> lock(gRegistryMutex);
    const pbvr_context handle = gNextHandle++;
    gRegistry.emplace(handle, std::move(box));
    *out = handle;
  });
}

pbvr_status pbvr_context_destroy(pbvr_context ctx) {
  std::shared_ptr<Box> box;
  {
    std::lock_guard<std::mutex> lock(gRegistryMutex);
    const auto it = gRegistry.find(ctx);
    if (it != gRegistry.end()) {
      box = std::move(it->second);
      gRegistry.erase(it);
    }
  }
  if (!box) {
    tHandleMessage = "pbvr_context_destroy: context " + std::to_string(ctx) +
                     " is not a live context (never created, or destroyed)";
    return PBVR_STATUS_INVALID_HANDLE;
  }
  return PBVR_STATUS_OK;  // the context goes with the last reference
}

const char* pbvr_error_message(pbvr_context ctx) {
  const std::shared_ptr<Box> box = find(ctx);
  // The box may die once the lock is gone: hand out a thread-local copy.
  thread_local std::string copy;
  copy = box ? box->message : tHandleMessage;
  return copy.c_str();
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
    const pbvr::ArrayView vx = arrayOf(x, "x", false), vy = arrayOf(y, "y", false),
                          vz = arrayOf(z, "z", false), vt = arrayOf(tets, "tets", true);
    require(vy.count == vx.count && vz.count == vx.count,
            "x, y and z have " + std::to_string(vx.count) + ", " + std::to_string(vy.count) +
                " and " + std::to_string(vz.count) + " values; they must be equal");
    require(cell_count > 0, "cell_count " + std::to_string(cell_count) + " must be positive");
    require(vt.count == 4 * cell_count,
            "tets has " + std::to_string(vt.count) +
                " indices, expected 4 * cell_count = " + std::to_string(4 * cell_count));
    require(vt.strideBytes == 0 || vt.strideBytes == pbvr::valueTypeSize(vt.type),
            "tets must be packed (stride 0 or the element size)");
    context.shareMesh({vx, vy, vz}, {vt.data, vt.type, cell_count});
  });
}

pbvr_status pbvr_share_field(pbvr_context ctx, const char* name, const pbvr_array* values) {
  return onContext(ctx, "pbvr_share_field", [&](InSituContext& context) {
    context.shareField(nameOf(name), arrayOf(values, "values", false));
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
    require(std::isfinite(particles) && particles >= 0.0 &&
                particles <= static_cast<double>(pbvr::RenderSettings::kMaxParticleBudget),
            "particles " + std::to_string(particles) + " is not in [0, 2^40]");
    pbvr::RenderSettings settings = context.settings();
    settings.particleBudget = static_cast<std::uint64_t>(std::llround(particles));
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
    require(eye != nullptr && target != nullptr && up != nullptr,
            "eye, target and up must not be null");
    pbvr::Camera camera;
    camera.eye = {eye[0], eye[1], eye[2]};
    camera.target = {target[0], target[1], target[2]};
    camera.up = {up[0], up[1], up[2]};
    camera.fovYDegrees = fov_y_degrees;
    context.setCamera(camera);
  });
}

pbvr_status pbvr_set_transfer_function(pbvr_context ctx, const float* rgba, int32_t entries,
                                       float range_min, float range_max) {
  return onContext(ctx, "pbvr_set_transfer_function", [&](InSituContext& context) {
    require(rgba != nullptr, "rgba is a null pointer");
    require(entries >= 2 && entries <= 65536,
            "entries " + std::to_string(entries) + " is not in 2..65536");
    std::vector<pbvr::Rgba> table(static_cast<std::size_t>(entries));
    for (std::size_t i = 0; i < table.size(); ++i)
      table[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
    const bool fieldRange = range_min == range_max;
    pbvr::TransferFunction tf(std::move(table), fieldRange ? 0.0f : range_min,
                              fieldRange ? 1.0f : range_max);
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
