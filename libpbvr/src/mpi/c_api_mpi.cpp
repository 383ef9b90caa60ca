// pbvr: the C API over MPI ranks (pbvr/pbvr_mpi.h) over
// DistributedInSituContext; handles and errors as pbvr.h's (c_api_support.hpp).
#include "pbvr/pbvr_mpi.h"

#include <mpi.h>

#include <cmath>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "c_api_support.hpp"
#include "pbvr/image.hpp"
#include "pbvr/mpi_insitu.hpp"

namespace {

using pbvr::capi::require;
using pbvr::mpi::DistributedInSituContext;

pbvr::capi::Registry<DistributedInSituContext>& registry() {
  static pbvr::capi::Registry<DistributedInSituContext> contexts;
  return contexts;
}

/// registry().on, with MpiError (a failed MPI call, or the step failed on
/// another rank) as PBVR_STATUS_MPI_ERROR rather than an internal error.
template <typename Work>
pbvr_status onContext(pbvr_mpi_context ctx, const char* function, Work&& work) {
  std::string mpiFailure;
  const pbvr_status status = registry().on(ctx, function, [&](DistributedInSituContext& context) {
    try {
      work(context);
    } catch (const pbvr::mpi::MpiError& error) {
      mpiFailure = error.what();
    }
  });
  if (status != PBVR_STATUS_OK || mpiFailure.empty()) return status;
  if (const auto box = registry().find(ctx))
    box->message = std::string(function) + ": " + mpiFailure;
  return PBVR_STATUS_MPI_ERROR;
}

}  // namespace

extern "C" {

pbvr_status pbvr_mpi_context_create(int32_t backend, int32_t fortran_comm, pbvr_mpi_context* out) {
  std::string& message = registry().handleMessage();
  std::string mpiFailure;
  const pbvr_status status = pbvr::capi::guarded(message, [&] {
    require(out != nullptr, "pbvr_mpi_context_create: out is a null pointer");
    require(backend >= PBVR_BACKEND_AUTO && backend <= PBVR_BACKEND_CUDA,
            "pbvr_mpi_context_create: backend " + std::to_string(backend) +
                " is not PBVR_BACKEND_AUTO, _CPU or _CUDA");
    int initialized = 0;
    MPI_Initialized(&initialized);
    require(initialized != 0, "pbvr_mpi_context_create: MPI is not initialized (MPI_Init first)");
    const MPI_Comm comm = MPI_Comm_f2c(fortran_comm);
    require(comm != MPI_COMM_NULL, "pbvr_mpi_context_create: the communicator is MPI_COMM_NULL");
    static constexpr pbvr::BackendKind kKinds[] = {pbvr::BackendKind::Auto, pbvr::BackendKind::Cpu,
                                                   pbvr::BackendKind::Cuda};
    try {
      *out = registry().add(std::make_unique<DistributedInSituContext>(comm, kKinds[backend]));
    } catch (const pbvr::mpi::MpiError& error) {
      mpiFailure = error.what();
    }
  });
  if (status != PBVR_STATUS_OK || mpiFailure.empty()) return status;
  message = "pbvr_mpi_context_create: " + mpiFailure;
  return PBVR_STATUS_MPI_ERROR;
}

pbvr_status pbvr_mpi_context_destroy(pbvr_mpi_context ctx) {
  if (!registry().remove(ctx)) {
    registry().handleMessage() = registry().missing("pbvr_mpi_context_destroy", ctx);
    return PBVR_STATUS_INVALID_HANDLE;
  }
  return PBVR_STATUS_OK;
}

const char* pbvr_mpi_error_message(pbvr_mpi_context ctx) {
  return registry().message(ctx);
}

pbvr_status pbvr_mpi_share_mesh(pbvr_mpi_context ctx, const pbvr_array* x, const pbvr_array* y,
                                const pbvr_array* z, const pbvr_array* tets, int64_t cell_count,
                                const pbvr_array* cell_ids) {
  return onContext(ctx, "pbvr_mpi_share_mesh", [&](DistributedInSituContext& context) {
    // An argument bad on one rank only fails that rank's step inside the
    // context's agreement, so the checks that can differ run there.
    std::vector<std::int64_t> ids;
    std::string failure;
    pbvr::PointsView points;
    pbvr::TetsView cells;
    try {
      const auto mesh = pbvr::capi::meshOf(x, y, z, tets, cell_count);
      points = mesh.first;
      cells = mesh.second;
      if (cell_ids != nullptr) {
        const pbvr::ArrayView view = pbvr::capi::arrayOf(cell_ids, "cell_ids", true);
        require(view.count == cell_count, "cell_ids has " + std::to_string(view.count) +
                                              " values for " + std::to_string(cell_count) +
                                              " cells");
        ids.resize(static_cast<std::size_t>(view.count));
        for (std::int64_t c = 0; c < view.count; ++c)
          ids[static_cast<std::size_t>(c)] = static_cast<std::int64_t>(view.at(c));
      }
    } catch (const pbvr::Error& error) {
      failure = error.what();
    }
    if (!failure.empty())
      context.failTogether(failure);
    else
      context.shareMesh(points, cells, ids);
  });
}

pbvr_status pbvr_mpi_share_field(pbvr_mpi_context ctx, const char* name, const pbvr_array* values) {
  return onContext(ctx, "pbvr_mpi_share_field", [&](DistributedInSituContext& context) {
    std::string field, failure;
    pbvr::ArrayView view;
    try {
      field = pbvr::capi::nameOf(name);
      view = pbvr::capi::arrayOf(values, "values", false);
    } catch (const pbvr::Error& error) {
      failure = error.what();
    }
    if (!failure.empty())
      context.failTogether(failure);
    else
      context.shareField(field, view);
  });
}

pbvr_status pbvr_mpi_update_field(pbvr_mpi_context ctx, const char* name) {
  return onContext(ctx, "pbvr_mpi_update_field", [&](DistributedInSituContext& context) {
    context.updateField(pbvr::capi::nameOf(name));
  });
}

pbvr_status pbvr_mpi_select_field(pbvr_mpi_context ctx, const char* name) {
  return onContext(ctx, "pbvr_mpi_select_field", [&](DistributedInSituContext& context) {
    context.selectField(pbvr::capi::nameOf(name));
  });
}

pbvr_status pbvr_mpi_set_image_size(pbvr_mpi_context ctx, int32_t width, int32_t height) {
  return onContext(ctx, "pbvr_mpi_set_image_size", [&](DistributedInSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.width = width;
    settings.height = height;
    context.setSettings(settings);
  });
}

pbvr_status pbvr_mpi_set_particle_budget(pbvr_mpi_context ctx, double particles) {
  return onContext(ctx, "pbvr_mpi_set_particle_budget", [&](DistributedInSituContext& context) {
    pbvr::RenderSettings settings = context.settings();
    settings.particleBudget = pbvr::capi::particleBudgetOf(particles);
    context.setSettings(settings);
  });
}

pbvr_status pbvr_mpi_set_camera(pbvr_mpi_context ctx, const double eye[3], const double target[3],
                                const double up[3], double fov_y_degrees) {
  return onContext(ctx, "pbvr_mpi_set_camera", [&](DistributedInSituContext& context) {
    context.setCamera(pbvr::capi::cameraOf(eye, target, up, fov_y_degrees));
  });
}

pbvr_status pbvr_mpi_set_transfer_function(pbvr_mpi_context ctx, const float* rgba, int32_t entries,
                                           float range_min, float range_max) {
  return onContext(ctx, "pbvr_mpi_set_transfer_function", [&](DistributedInSituContext& context) {
    bool fieldRange = false;
    const pbvr::TransferFunction tf =
        pbvr::capi::transferFunctionOf(rgba, entries, range_min, range_max, fieldRange);
    context.setTransferFunction(
        tf, fieldRange ? pbvr::InSituContext::TfRange::Field : pbvr::InSituContext::TfRange::Fixed);
  });
}

pbvr_status pbvr_mpi_render(pbvr_mpi_context ctx) {
  return onContext(ctx, "pbvr_mpi_render",
                   [&](DistributedInSituContext& context) { context.render(); });
}

pbvr_status pbvr_mpi_image_size(pbvr_mpi_context ctx, int32_t* width, int32_t* height) {
  return onContext(ctx, "pbvr_mpi_image_size", [&](DistributedInSituContext& context) {
    require(width != nullptr && height != nullptr, "width and height must not be null");
    *width = context.settings().width;
    *height = context.settings().height;
  });
}

pbvr_status pbvr_mpi_copy_image(pbvr_mpi_context ctx, float* rgba, int64_t capacity) {
  return onContext(ctx, "pbvr_mpi_copy_image", [&](DistributedInSituContext& context) {
    // Collective: it runs before rank 0 checks its own arguments.
    const pbvr::Image image = context.gather(0);
    if (context.rank() != 0) return;
    const auto floats = static_cast<std::int64_t>(image.pixels.size()) * 4;
    require(rgba != nullptr, "rgba is a null pointer");
    require(capacity >= floats,
            "capacity " + std::to_string(capacity) + " floats; the " + std::to_string(image.width) +
                "x" + std::to_string(image.height) + " image needs " + std::to_string(floats));
    std::memcpy(rgba, image.pixels.data(), static_cast<std::size_t>(floats) * sizeof(float));
  });
}

pbvr_status pbvr_mpi_write_png(pbvr_mpi_context ctx, const char* path) {
  return onContext(ctx, "pbvr_mpi_write_png", [&](DistributedInSituContext& context) {
    // Collective: it runs before rank 0 checks its own arguments.
    const pbvr::Image image = context.gather(0);
    if (context.rank() != 0) return;
    require(path != nullptr, "path is a null pointer");
    pbvr::writePng(path, image);
  });
}

pbvr_status pbvr_mpi_frame_counts(pbvr_mpi_context ctx, int64_t* cells,
                                  uint64_t* particles_emitted) {
  return onContext(ctx, "pbvr_mpi_frame_counts", [&](DistributedInSituContext& context) {
    require(cells != nullptr && particles_emitted != nullptr,
            "cells and particles_emitted must not be null");
    unsigned long long emitted = context.lastStats().frame.particlesEmitted;
    if (MPI_Allreduce(MPI_IN_PLACE, &emitted, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM,
                      context.communicator()) != MPI_SUCCESS)
      throw pbvr::mpi::MpiError("MPI_Allreduce failed");
    *cells = context.totalCells();
    *particles_emitted = emitted;
  });
}

}  // extern "C"
