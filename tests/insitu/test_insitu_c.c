/* The in-situ C API, from C (C99): layouts read in place or converted,
 * updates, and every kind of invalid call. Exit status 0 when all checks
 * pass; each failure prints its line. Backend: argv[1] ("cpu" or "cuda"),
 * default cpu. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pbvr/pbvr.h"

static int failures = 0;

#define CHECK(condition)                                                            \
  do {                                                                              \
    if (!(condition)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      ++failures;                                                                   \
    }                                                                               \
  } while (0)

#define CHECK_OK(call)                                                                     \
  do {                                                                                     \
    pbvr_status status_ = (call);                                                          \
    if (status_ != PBVR_STATUS_OK) {                                                       \
      fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #call, (int)status_); \
      ++failures;                                                                          \
    }                                                                                      \
  } while (0)

#define N 7 /* points per axis */
#define POINTS (N * N * N)
#define CELLS (6 * (N - 1) * (N - 1) * (N - 1))
#define WIDTH 64
#define HEIGHT 48

static float x[POINTS], y[POINTS], z[POINTS], field[POINTS];
static double xd[POINTS], yd[POINTS], zd[POINTS], fieldd[POINTS];
static float xyz[3 * POINTS]; /* interleaved */
static float fieldStrided[2 * POINTS];
static int32_t tets[4 * CELLS];
static int64_t tets64[4 * CELLS];
static int backend = PBVR_BACKEND_CPU;

/* A cube of (N-1)^3 cells, each cut into 6 tets around its main diagonal. */
static void makeMesh(void) {
  static const int cut[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  int i, j, k, c = 0, t;
  for (k = 0; k < N; ++k)
    for (j = 0; j < N; ++j)
      for (i = 0; i < N; ++i) {
        int p = (k * N + j) * N + i;
        x[p] = (float)i / (N - 1);
        y[p] = (float)j / (N - 1);
        z[p] = (float)k / (N - 1);
        field[p] = x[p] * x[p] + y[p] - 0.5f * z[p];
      }
  for (k = 0; k + 1 < N; ++k)
    for (j = 0; j + 1 < N; ++j)
      for (i = 0; i + 1 < N; ++i) {
        int corner[8], b;
        for (b = 0; b < 8; ++b)
          corner[b] = ((k + (b >> 2 & 1)) * N + (j + (b >> 1 & 1))) * N + (i + (b & 1));
        for (t = 0; t < 6; ++t, ++c) {
          int v;
          for (v = 0; v < 4; ++v) tets[4 * c + v] = corner[cut[t][v]];
        }
      }
  for (i = 0; i < POINTS; ++i) {
    xd[i] = x[i];
    yd[i] = y[i];
    zd[i] = z[i];
    fieldd[i] = field[i];
    xyz[3 * i] = x[i];
    xyz[3 * i + 1] = y[i];
    xyz[3 * i + 2] = z[i];
    fieldStrided[2 * i] = field[i];
    fieldStrided[2 * i + 1] = -1e30f; /* never read */
  }
  for (i = 0; i < 4 * CELLS; ++i) tets64[i] = tets[i];
}

static pbvr_array floats(const float* data, int64_t count, int64_t stride) {
  pbvr_array a;
  a.data = data;
  a.type = PBVR_TYPE_FLOAT32;
  a.count = count;
  a.stride_bytes = stride;
  return a;
}

static pbvr_array doubles(const double* data, int64_t count) {
  pbvr_array a;
  a.data = data;
  a.type = PBVR_TYPE_FLOAT64;
  a.count = count;
  a.stride_bytes = 0;
  return a;
}

static pbvr_array indices(const void* data, int type, int64_t count) {
  pbvr_array a;
  a.data = data;
  a.type = type;
  a.count = count;
  a.stride_bytes = 0;
  return a;
}

static pbvr_context newContext(void) {
  pbvr_context ctx = 0;
  CHECK_OK(pbvr_context_create(backend, 0, &ctx));
  CHECK_OK(pbvr_set_image_size(ctx, WIDTH, HEIGHT));
  CHECK_OK(pbvr_set_particle_budget(ctx, 2e5));
  return ctx;
}

/* Renders and copies the image into out (WIDTH * HEIGHT * 4 floats). */
static void renderInto(pbvr_context ctx, float* out, pbvr_frame_stats* stats) {
  CHECK_OK(pbvr_render(ctx));
  CHECK_OK(pbvr_copy_image(ctx, out, (int64_t)WIDTH * HEIGHT * 4));
  CHECK_OK(pbvr_get_frame_stats(ctx, stats));
}

static int sameImage(const float* a, const float* b) {
  return memcmp(a, b, sizeof(float) * WIDTH * HEIGHT * 4) == 0;
}

static float packed[WIDTH * HEIGHT * 4], other[WIDTH * HEIGHT * 4];

static void layouts(void) {
  pbvr_frame_stats stats;
  pbvr_context ctx = newContext();
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(field, POINTS, 0);
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, packed, &stats);
  CHECK(stats.bytes_converted == 0); /* read in place */
  CHECK(stats.cells == CELLS);
  CHECK(stats.particles_projected > 0);
  CHECK(stats.frames_averaged == 1);
  CHECK_OK(pbvr_context_destroy(ctx));

  /* Interleaved xyz, strided field, int64 tets: converted, same image. */
  ctx = newContext();
  ax = floats(xyz, POINTS, 12);
  ay = floats(xyz + 1, POINTS, 12);
  az = floats(xyz + 2, POINTS, 12);
  at = indices(tets64, PBVR_TYPE_INT64, 4 * CELLS);
  af = floats(fieldStrided, POINTS, 8);
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, other, &stats);
  CHECK(stats.bytes_converted == (uint64_t)(4 * 4 * POINTS + 16 * CELLS));
  CHECK(sameImage(packed, other));
  CHECK_OK(pbvr_context_destroy(ctx));

  /* Doubles: converted, same image (the values are floats' exactly). */
  ctx = newContext();
  ax = doubles(xd, POINTS);
  ay = doubles(yd, POINTS);
  az = doubles(zd, POINTS);
  at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS);
  af = doubles(fieldd, POINTS);
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, other, &stats);
  CHECK(stats.bytes_converted == (uint64_t)(4 * 4 * POINTS));
  CHECK(sameImage(packed, other));
  CHECK_OK(pbvr_context_destroy(ctx));
}

static void updates(void) {
  pbvr_frame_stats stats;
  float updated[POINTS];
  int i;
  pbvr_context ctx = newContext(), fresh;
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(updated, POINTS, 0);
  for (i = 0; i < POINTS; ++i) updated[i] = field[i];
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, other, &stats);
  /* The solver writes new values in place, then says so. */
  for (i = 0; i < POINTS; ++i) updated[i] = sinf(3.0f * x[i]) * z[i];
  CHECK_OK(pbvr_update_field(ctx, "f"));
  renderInto(ctx, packed, &stats);
  CHECK(stats.bytes_converted == 0);
  fresh = newContext();
  CHECK_OK(pbvr_share_mesh(fresh, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(fresh, "f", &af));
  renderInto(fresh, other, &stats);
  CHECK(sameImage(packed, other)); /* the update renders what a fresh render does */
  CHECK_OK(pbvr_context_destroy(fresh));

  /* A second field, selected. */
  af = floats(field, POINTS, 0);
  CHECK_OK(pbvr_share_field(ctx, "g", &af));
  CHECK_OK(pbvr_select_field(ctx, "g"));
  renderInto(ctx, other, &stats);
  CHECK(!sameImage(packed, other));
  CHECK_OK(pbvr_write_png(ctx, "insitu_c.png"));
  CHECK_OK(pbvr_context_destroy(ctx));
}

/* PBVR_SNAPSHOT_FIELDS: the solver overwrites its field right after the
 * update; the frame shows the values of the update. An unknown flag is an
 * invalid argument. */
static void snapshots(void) {
  pbvr_frame_stats stats;
  float values[POINTS];
  int i;
  pbvr_context ctx = 0, plain;
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(values, POINTS, 0);
  CHECK(pbvr_context_create(backend, 4u, &ctx) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK_OK(pbvr_context_create(backend, PBVR_SNAPSHOT_FIELDS, &ctx));
  CHECK_OK(pbvr_set_image_size(ctx, WIDTH, HEIGHT));
  CHECK_OK(pbvr_set_particle_budget(ctx, 2e5));
  for (i = 0; i < POINTS; ++i) values[i] = field[i];
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  for (i = 0; i < POINTS; ++i) values[i] = -1e30f; /* the solver's next step */
  CHECK_OK(pbvr_render_async(ctx, NULL));
  CHECK_OK(pbvr_frame_wait(ctx));
  CHECK_OK(pbvr_copy_image(ctx, packed, (int64_t)WIDTH * HEIGHT * 4));
  CHECK_OK(pbvr_get_frame_stats(ctx, &stats));
  CHECK(stats.bytes_converted == sizeof(float) * POINTS); /* the copy of the field */
  plain = newContext();
  af = floats(field, POINTS, 0);
  CHECK_OK(pbvr_share_mesh(plain, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(plain, "f", &af));
  renderInto(plain, other, &stats);
  CHECK(sameImage(packed, other));
  CHECK_OK(pbvr_context_destroy(plain));
  CHECK_OK(pbvr_context_destroy(ctx));
}

static void invalidCalls(void) {
  pbvr_context ctx = newContext(), dead;
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(field, POINTS, 0);
  pbvr_array shortY = floats(y, POINTS - 1, 0), bad = af;
  pbvr_frame_stats stats;
  float tiny[4];
  int32_t badTets[4 * CELLS];

  CHECK(pbvr_render(ctx) == PBVR_STATUS_INVALID_ARGUMENT); /* nothing shared */
  CHECK(strstr(pbvr_error_message(ctx), "mesh") != NULL);
  CHECK(pbvr_share_field(ctx, "f", &af) == PBVR_STATUS_INVALID_ARGUMENT); /* before the mesh */
  CHECK(pbvr_share_mesh(ctx, NULL, &ay, &az, &at, CELLS) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(strstr(pbvr_error_message(ctx), "x is a null pointer") != NULL);
  CHECK(pbvr_share_mesh(ctx, &ax, &shortY, &az, &at, CELLS) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS + 1) == PBVR_STATUS_INVALID_ARGUMENT);
  bad.type = 99;
  CHECK(pbvr_share_mesh(ctx, &bad, &ay, &az, &at, CELLS) == PBVR_STATUS_INVALID_ARGUMENT);
  memcpy(badTets, tets, sizeof badTets);
  badTets[17] = POINTS; /* out of range */
  bad = indices(badTets, PBVR_TYPE_INT32, 4 * CELLS);
  CHECK(pbvr_share_mesh(ctx, &ax, &ay, &az, &bad, CELLS) == PBVR_STATUS_INVALID_MESH);
  CHECK(strstr(pbvr_error_message(ctx), "tet 4") != NULL);

  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK(strcmp(pbvr_error_message(ctx), "") == 0);
  CHECK(pbvr_share_field(ctx, NULL, &af) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_share_field(ctx, "f", NULL) == PBVR_STATUS_INVALID_ARGUMENT);
  bad = floats(field, POINTS + 1, 0);
  CHECK(pbvr_share_field(ctx, "f", &bad) == PBVR_STATUS_INVALID_MESH);
  CHECK(pbvr_update_field(ctx, "nope") == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_copy_image(ctx, tiny, 4) == PBVR_STATUS_INVALID_ARGUMENT); /* no frame yet */
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  CHECK(pbvr_set_image_size(ctx, 0, 10) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_set_subpixel_level(ctx, 17) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_set_particle_budget(ctx, -1.0) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_set_transfer_function(ctx, tiny, 1, 0.0f, 1.0f) == PBVR_STATUS_INVALID_ARGUMENT);
  {
    const double eye[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    CHECK(pbvr_set_camera(ctx, eye, eye, up, 30.0) == PBVR_STATUS_INVALID_ARGUMENT);
  }
  CHECK(pbvr_write_png(ctx, NULL) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_set_target_error(ctx, 0.01, 0.0, 10) == PBVR_STATUS_INVALID_ARGUMENT); /* no run */

  /* After all that, the context works and kept its settings. */
  renderInto(ctx, packed, &stats);
  CHECK(stats.particles_projected > 0);
  {
    int32_t w = 0, h = 0;
    CHECK_OK(pbvr_image_size(ctx, &w, &h));
    CHECK(w == WIDTH && h == HEIGHT);
  }
  CHECK(pbvr_copy_image(ctx, tiny, 4) == PBVR_STATUS_INVALID_ARGUMENT); /* too small */
  CHECK(pbvr_write_png(ctx, "/nonexistent-dir/x.png") == PBVR_STATUS_FILE_ERROR);

  /* Handles: destroyed, never created, null out-pointer, bad backend. */
  dead = ctx;
  CHECK_OK(pbvr_context_destroy(ctx));
  CHECK(pbvr_render(dead) == PBVR_STATUS_INVALID_HANDLE);
  CHECK(strstr(pbvr_error_message(dead), "not a live context") != NULL);
  CHECK(pbvr_context_destroy(dead) == PBVR_STATUS_INVALID_HANDLE);
  CHECK(pbvr_render(0) == PBVR_STATUS_INVALID_HANDLE);
  CHECK(pbvr_context_create(PBVR_BACKEND_CPU, 0, NULL) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_context_create(7, 0, &ctx) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK(pbvr_context_create(PBVR_BACKEND_CPU, 8u, &ctx) == PBVR_STATUS_INVALID_ARGUMENT);
}

/* A share budget whose fewest particles cost more than the share skips calls,
 * and pbvr_frame_due says so first. */
static void shareBudgetSkips(void) {
  pbvr_frame_stats stats;
  pbvr_context ctx = newContext();
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(field, POINTS, 0);
  int32_t due = 0;
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  CHECK_OK(pbvr_frame_due(ctx, &due));
  CHECK(due == 1); /* no budget */
  CHECK(pbvr_frame_due(ctx, NULL) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK_OK(pbvr_set_particle_budget(ctx, 1e4)); /* the controller's fewest */
  CHECK_OK(pbvr_set_time_budget(ctx, 0.0, 0.01));
  renderInto(ctx, packed, &stats);
  CHECK(stats.skipped == 0 && stats.frame_ms > 0.0 && stats.frame_ms >= stats.render_ms);
  /* 1% of the wall time: the next frame is due after 99 frames' time. */
  CHECK_OK(pbvr_frame_due(ctx, &due));
  CHECK(due == 0);
  renderInto(ctx, other, &stats);
  CHECK(stats.skipped == 1 && stats.skipped_calls == 1);
  CHECK(sameImage(packed, other));
  CHECK_OK(pbvr_set_time_budget(ctx, 0.0, 0.0));
  CHECK_OK(pbvr_frame_due(ctx, &due));
  CHECK(due == 1);
  renderInto(ctx, other, &stats);
  CHECK(stats.skipped == 0 && stats.skipped_calls == 0);
  CHECK_OK(pbvr_context_destroy(ctx));
}

static void asynchronous(void) {
  pbvr_frame_stats stats;
  pbvr_context ctx = newContext();
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(field, POINTS, 0);
  pbvr_status status;
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, packed, &stats);
  CHECK_OK(pbvr_render_async(ctx, NULL));
  do {
    status = pbvr_frame_query(ctx);
  } while (status == PBVR_STATUS_NOT_READY);
  CHECK(status == PBVR_STATUS_OK);
  CHECK_OK(pbvr_frame_wait(ctx));
  CHECK_OK(pbvr_copy_image(ctx, other, (int64_t)WIDTH * HEIGHT * 4));
  CHECK(sameImage(packed, other));
  CHECK_OK(pbvr_frame_wait(ctx)); /* nothing in flight: returns at once */
  if (backend == PBVR_BACKEND_CPU) {
    const float* device = NULL;
    CHECK_OK(pbvr_set_image_on_device(ctx, 1)); /* the CPU keeps host images */
    renderInto(ctx, other, &stats);
    CHECK(pbvr_device_image(ctx, &device) == PBVR_STATUS_INVALID_ARGUMENT);
  }
  CHECK(pbvr_set_image_on_device(ctx, 2) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK_OK(pbvr_context_destroy(ctx));
}

static void progressive(void) {
  pbvr_frame_stats stats;
  pbvr_context ctx = 0;
  pbvr_array ax = floats(x, POINTS, 0), ay = floats(y, POINTS, 0), az = floats(z, POINTS, 0);
  pbvr_array at = indices(tets, PBVR_TYPE_INT32, 4 * CELLS), af = floats(field, POINTS, 0);
  CHECK_OK(pbvr_context_create(backend, PBVR_PROGRESSIVE, &ctx));
  CHECK_OK(pbvr_set_image_size(ctx, WIDTH, HEIGHT));
  CHECK_OK(pbvr_share_mesh(ctx, &ax, &ay, &az, &at, CELLS));
  CHECK_OK(pbvr_share_field(ctx, "f", &af));
  renderInto(ctx, packed, &stats);
  renderInto(ctx, packed, &stats);
  renderInto(ctx, packed, &stats);
  CHECK(stats.frames_averaged == 3);
  CHECK(stats.estimated_rmse > 0.0);
  CHECK_OK(pbvr_update_field(ctx, "f")); /* new values: a new run */
  renderInto(ctx, packed, &stats);
  CHECK(stats.frames_averaged == 1);
  CHECK(stats.estimated_rmse != stats.estimated_rmse); /* NaN: one frame */
  /* Render until: one call averages frames to the target, or the limit. */
  CHECK_OK(pbvr_set_target_error(ctx, 0.05, 0.0, 1000));
  renderInto(ctx, packed, &stats);
  CHECK(stats.stopped_by == 1);
  CHECK(stats.estimated_rmse < 0.05);
  CHECK(stats.frames_averaged >= 4);
  CHECK_OK(pbvr_set_target_error(ctx, 1e-9, 0.0, 3)); /* 3 more frames of the same run */
  {
    const int32_t before = stats.frames_averaged;
    renderInto(ctx, packed, &stats);
    CHECK(stats.stopped_by == 3);
    CHECK(stats.frames_averaged == before + 3);
  }
  CHECK(pbvr_set_target_error(ctx, -1.0, 0.0, 10) == PBVR_STATUS_INVALID_ARGUMENT);
  CHECK_OK(pbvr_context_destroy(ctx));
}

int main(int argc, char** argv) {
  if (argc > 1) backend = strcmp(argv[1], "cuda") == 0 ? PBVR_BACKEND_CUDA : PBVR_BACKEND_CPU;
  makeMesh();
  layouts();
  updates();
  snapshots();
  invalidCalls();
  asynchronous();
  shareBudgetSkips();
  progressive();
  if (failures > 0) {
    fprintf(stderr, "test_insitu_c: %d check(s) failed\n", failures);
    return 1;
  }
  printf("test_insitu_c: every check passed\n");
  return 0;
}
