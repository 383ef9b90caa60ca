/* pbvr: the in-situ C API (C99; Fortran binds it with iso_c_binding).
 *
 * A solver creates a context, shares its mesh and fields (read in place when
 * their layout allows, see below), sets the view and renders frames:
 *
 *   pbvr_context ctx;
 *   pbvr_context_create(PBVR_BACKEND_AUTO, 0, &ctx);
 *   pbvr_share_mesh(ctx, &x, &y, &z, &tets, cell_count);
 *   pbvr_share_field(ctx, "T", &t);
 *   for (step...) { advance(t); pbvr_update_field(ctx, "T"); pbvr_render(ctx); }
 *   pbvr_context_destroy(ctx);
 *
 * Every call returns a pbvr_status; on failure pbvr_error_message(ctx) names
 * the argument and the problem, the call changed nothing, and the context
 * stays usable. No C++ exception crosses this header.
 *
 * Read in place: float32 coordinates as three packed arrays (stride 0 or 4),
 * int32 tets and float32 packed fields are read where they are, with no
 * copy. Other layouts (float64, strided, interleaved, int64) are converted
 * once, when shared or updated, into the context's own float arrays; the
 * next frame's stats say how many bytes (bytes_converted).
 *
 * Lifetime rule: pbvr reads a shared array during the share/update call and,
 * if it was read in place, during every frame until the mesh or field is
 * shared again or the context is destroyed. A frame reads the arrays until
 * pbvr_render returns or, for pbvr_render_async, until pbvr_frame_query says
 * PBVR_STATUS_OK or pbvr_frame_wait returns; between frames the solver may
 * write its arrays, and calls pbvr_update_field (or pbvr_share_mesh for moved
 * points) before rendering the new values. pbvr_update_field reads the values
 * at once: call it when the solver's step that wrote them has finished.
 *
 * Memory: host arrays, or arrays in GPU memory of the current CUDA device
 * (found with cudaPointerGetAttributes) on a CUDA context: those are
 * validated and measured by kernels and read where they are; frames upload
 * nothing (bytes_uploaded 0 but for a changed transfer function). A mesh and
 * its fields must be in one memory.
 *
 * Threads: calls on one context must not overlap; different contexts may be
 * used from different threads at once.
 */
#ifndef PBVR_PBVR_H
#define PBVR_PBVR_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pbvr_status {
  PBVR_STATUS_OK = 0,
  PBVR_STATUS_INVALID_ARGUMENT = 1, /* a null pointer, a bad size, enum or setting */
  PBVR_STATUS_INVALID_HANDLE = 2,   /* a context never created or already destroyed */
  PBVR_STATUS_INVALID_MESH = 3,     /* validation failed: an index out of range, a NaN, ... */
  PBVR_STATUS_BACKEND_UNAVAILABLE = 4,
  PBVR_STATUS_OUT_OF_MEMORY = 5,
  PBVR_STATUS_FILE_ERROR = 6,
  PBVR_STATUS_UNSUPPORTED = 7,   /* valid, but not done by this version (the message says) */
  PBVR_STATUS_BACKEND_ERROR = 8, /* a CUDA call failed */
  PBVR_STATUS_INTERNAL_ERROR = 9,
  PBVR_STATUS_NOT_READY = 10, /* pbvr_frame_query: the frame is still running */
  PBVR_STATUS_MPI_ERROR = 11  /* pbvr/pbvr_mpi.h: an MPI call failed, or another rank's part did */
} pbvr_status;

typedef enum pbvr_backend {
  PBVR_BACKEND_AUTO = 0, /* CUDA when a GPU is present, else the CPU */
  PBVR_BACKEND_CPU = 1,
  PBVR_BACKEND_CUDA = 2
} pbvr_backend;

typedef enum pbvr_type {
  PBVR_TYPE_FLOAT32 = 0,
  PBVR_TYPE_FLOAT64 = 1,
  PBVR_TYPE_INT32 = 2,
  PBVR_TYPE_INT64 = 3
} pbvr_type;

/* A strided array the solver owns. stride_bytes 0: packed. */
typedef struct pbvr_array {
  const void* data;
  int32_t type; /* a pbvr_type */
  int64_t count;
  int64_t stride_bytes;
} pbvr_array;

/* A context handle: a number, never reused, so a destroyed one is recognised. */
typedef uint64_t pbvr_context;

/* flags of pbvr_context_create */
#define PBVR_PROGRESSIVE 1u /* average frames while field, view and settings stay */
/* pbvr_share_field and pbvr_update_field copy the values into the context's
 * own buffer (device to device for GPU arrays) before they return: the solver
 * may overwrite the field at once, even during an asynchronous frame. The
 * copies count in bytes_converted. */
#define PBVR_SNAPSHOT_FIELDS 2u

pbvr_status pbvr_context_create(int32_t backend, uint32_t flags, pbvr_context* out);
/* The same, rendering on the solver's cudaStream_t (its order, its priority)
 * instead of a stream pbvr creates at the lowest priority. */
pbvr_status pbvr_context_create_on_stream(int32_t backend, uint32_t flags, void* cuda_stream,
                                          pbvr_context* out);
pbvr_status pbvr_context_destroy(pbvr_context ctx);
/* The last failure's message for ctx (a message about the handle itself when
 * ctx is not a live context); "" after a success. Valid until the next call
 * on ctx from this thread. Never null. */
const char* pbvr_error_message(pbvr_context ctx);
/* "cpu" or "cuda" into name (capacity bytes, NUL-terminated). */
pbvr_status pbvr_backend_name(pbvr_context ctx, char* name, size_t capacity);

/* x, y, z: point_count values each (the same count); tets: 4 * cell_count
 * indices, zero-based, int32 or int64, packed. Drops the fields shared before. */
pbvr_status pbvr_share_mesh(pbvr_context ctx, const pbvr_array* x, const pbvr_array* y,
                            const pbvr_array* z, const pbvr_array* tets, int64_t cell_count);
/* Adds the field `name` (one value per point), or replaces it (an update).
 * The first field shared is the one rendered until pbvr_select_field. */
pbvr_status pbvr_share_field(pbvr_context ctx, const char* name, const pbvr_array* values);
/* The arrays of field `name` hold new values. */
pbvr_status pbvr_update_field(pbvr_context ctx, const char* name);
pbvr_status pbvr_select_field(pbvr_context ctx, const char* name);

/* Image size in pixels (1..32768), subpixel level l (1..16), particle budget. */
pbvr_status pbvr_set_image_size(pbvr_context ctx, int32_t width, int32_t height);
pbvr_status pbvr_set_subpixel_level(pbvr_context ctx, int32_t level);
pbvr_status pbvr_set_particle_budget(pbvr_context ctx, double particles);
pbvr_status pbvr_set_seed(pbvr_context ctx, uint64_t seed);
/* A perspective look-at camera; near/far are fitted to the mesh. Until set,
 * the whole mesh is framed from +z. */
pbvr_status pbvr_set_camera(pbvr_context ctx, const double eye[3], const double target[3],
                            const double up[3], double fov_y_degrees);
/* entries RGBA floats in [0, 1] (4 * entries values, 2..65536 entries) over
 * [range_min, range_max]; range_min == range_max: the selected field's range
 * at each frame (the default TF is a rainbow over that range). */
pbvr_status pbvr_set_transfer_function(pbvr_context ctx, const float* rgba, int32_t entries,
                                       float range_min, float range_max);

/* Lets the renderer take at most ms_per_frame milliseconds a frame, or the
 * share (in (0, 1)) of the wall time between frames: a damped controller
 * sizes each frame's particle budget from the frames before (share: the
 * target is share * the time between frame starts; never above the
 * budget set with pbvr_set_particle_budget) and settles within about 10
 * frames. Both 0: off. ms_per_frame counts GPU time on CUDA, wall time on
 * the CPU; share counts what a frame costs the solver (frame_ms), and skips
 * calls when a frame of the fewest particles still costs more than the share
 * (pbvr_frame_stats::skipped). */
pbvr_status pbvr_set_time_budget(pbvr_context ctx, double ms_per_frame, double share);

/* Progressive contexts (PBVR_PROGRESSIVE): each pbvr_render averages frames
 * until the estimated RMSE is below target_rmse (from 4 frames), or the next
 * frame would end past time_budget_ms, or max_frames more frames (0 for each:
 * no such rule; max_frames >= 1); while the field and view stay, the next
 * call refines the same run. */
pbvr_status pbvr_set_target_error(pbvr_context ctx, double target_rmse, double time_budget_ms,
                                  int32_t max_frames);

/* Renders a frame of the selected field (synchronous). */
pbvr_status pbvr_render(pbvr_context ctx);
/* Asynchronous (CUDA): returns once the frame is enqueued; it starts on the
 * GPU after cuda_event (a cudaEvent_t the solver recorded after writing its
 * arrays; NULL: at once). The shared arrays are read until pbvr_frame_query
 * says PBVR_STATUS_OK or pbvr_frame_wait returns; the image and stats are the
 * frame's after that. On the CPU (and for progressive frames) it renders
 * before returning. */
pbvr_status pbvr_render_async(pbvr_context ctx, void* cuda_event);
/* PBVR_STATUS_OK when no frame is in flight or it has finished, else
 * PBVR_STATUS_NOT_READY. Never waits. */
pbvr_status pbvr_frame_query(pbvr_context ctx);
/* Waits for the frame in flight. */
pbvr_status pbvr_frame_wait(pbvr_context ctx);
/* *due = 0 when a share budget would skip a pbvr_render called now, or its
 * last frame is still in flight; else 1 (always 1 without a share budget).
 * A solver that asks first can skip its pbvr_update_field calls too. */
pbvr_status pbvr_frame_due(pbvr_context ctx, int32_t* due);
/* 1: the CUDA backend keeps the image in GPU memory (pbvr_device_image);
 * 0 (default): host memory. */
pbvr_status pbvr_set_image_on_device(pbvr_context ctx, int32_t on_device);
/* The last image in GPU memory (width * height RGBA floats, row 0 at the
 * top), valid until the next frame: after pbvr_set_image_on_device(ctx, 1). */
pbvr_status pbvr_device_image(pbvr_context ctx, const float** rgba);
/* The last image: width * height RGBA floats, row 0 at the top, into rgba
 * (capacity floats). */
pbvr_status pbvr_copy_image(pbvr_context ctx, float* rgba, int64_t capacity);
pbvr_status pbvr_image_size(pbvr_context ctx, int32_t* width, int32_t* height);
pbvr_status pbvr_write_png(pbvr_context ctx, const char* path);

typedef struct pbvr_frame_stats {
  int64_t cells;
  uint64_t particles_generated;
  uint64_t particles_emitted;
  uint64_t particles_projected;
  uint64_t bytes_uploaded;   /* host to device, this frame */
  uint64_t bytes_downloaded; /* device to host, this frame */
  uint64_t bytes_converted;  /* shared arrays converted since the last frame */
  double total_ms;
  int32_t frames_averaged; /* 1, or the progressive run's length */
  double gpu_ms;           /* the frame's GPU time (CUDA events); 0 on the CPU */
  /* The time budget (pbvr_set_time_budget): */
  uint64_t particle_budget; /* the budget (or opacity-mode cap) the frame used */
  double render_ms;         /* the renderer's time: gpu_ms on CUDA, total_ms on the CPU */
  double solver_ms;         /* wall time from the previous frame's end to this one's start */
  double interval_ms;       /* wall time from the previous frame's start to this one's */
  double target_ms;         /* what the controller aimed at; 0 without a budget */
  double share;             /* render_ms / interval_ms */
  /* Progressive contexts: the estimated RMSE of the mean image (NaN before 2
   * frames), and what stopped pbvr_set_target_error's loop: 0 none, 1 the
   * target error, 2 the time budget, 3 the frame limit. */
  double estimated_rmse;
  int32_t stopped_by;
  /* The time budget, continued: what the frame cost the solver (the larger of
   * render_ms and the wall time spent in the frame's calls); 1 when a share
   * budget skipped this call (a frame of its fewest particles costs more than
   * the share: nothing was rendered, the image and the fields above are the
   * last frame's); the calls skipped since the budget was set. */
  double frame_ms;
  int32_t skipped;
  uint64_t skipped_calls;
} pbvr_frame_stats;

pbvr_status pbvr_get_frame_stats(pbvr_context ctx, pbvr_frame_stats* stats);

#ifdef __cplusplus
}
#endif

#endif /* PBVR_PBVR_H */
