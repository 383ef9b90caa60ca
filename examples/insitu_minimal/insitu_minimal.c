/* insitu_minimal: a stand-in solver coupled to pbvr through the C API.
 *
 * It advances a diffusing field on a tet mesh (explicit steps of the graph
 * Laplacian over the tets' edges) and renders it every K steps. The mesh and
 * the field are shared once, in place (float32 arrays and int32 tets: no
 * copy); after each solver step that is rendered, pbvr_update_field tells pbvr
 * the values changed.
 *
 * Usage: insitu_minimal [--steps N] [--every K] [--png FILE] [--share S] [--async]
 *                       [--points P] [--cpu]
 * (defaults 200 steps, a frame every 20, no PNG, no time budget, synchronous
 * frames, 33 points per axis). With a GPU (and a CUDA build) the solver's
 * step runs as CUDA kernels on arrays in GPU memory, on a stream of its own,
 * which pbvr reads in place; --cpu keeps both on the CPU. --share S gives the
 * renderer a time budget of S (0 < S < 1) of the wall time: the particle
 * budget shrinks, and when a frame of the fewest particles still costs more,
 * pbvr_frame_due says which steps to leave unrendered. --async renders
 * with pbvr_render_async: the frame runs beside the solver's next step, which
 * waits for it only before it writes the field (the lifetime rule).
 *
 * It runs the steps twice, first without pbvr (the solver alone), then with
 * a frame every K steps, and prints both wall times per step: their ratio is
 * what rendering costs the solver. Exits 0. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pbvr/pbvr.h"
#include "solver_gpu.h"

static double seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define TRY(call)                                                                  \
  do {                                                                             \
    if ((call) != PBVR_STATUS_OK) {                                                \
      fprintf(stderr, "insitu_minimal: %s: %s\n", #call, pbvr_error_message(ctx)); \
      return 1;                                                                    \
    }                                                                              \
  } while (0)

int main(int argc, char** argv) {
  static const int cut[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  int steps = 200, every = 20, forceCpu = 0, async = 0, gpu = 0, n = 33, arg;
  int points, cells;
  const char* png = NULL;
  double share = 0.0;
  float *x, *y, *z, *t, *dt;
  int* tets;
  pbvr_context ctx = 0;
  pbvr_frame_stats stats;
  double aloneSeconds = 0.0, coupledSeconds = 0.0, updateSeconds = 0.0, renderSeconds = 0.0;
  int i, j, k, c = 0, step, frames = 0, skipped = 0, inFlight = 0, phase;
  double solverMemory = 0.0, pbvrMemory = 0.0;
  char backend[16];
  for (arg = 1; arg < argc; ++arg) {
    const char* next = arg + 1 < argc ? argv[arg + 1] : NULL;
    if (strcmp(argv[arg], "--cpu") == 0) {
      forceCpu = 1;
    } else if (strcmp(argv[arg], "--async") == 0) {
      async = 1;
    } else if (next && strcmp(argv[arg], "--points") == 0) {
      n = atoi(next), ++arg;
    } else if (next && strcmp(argv[arg], "--steps") == 0) {
      steps = atoi(next), ++arg;
    } else if (next && strcmp(argv[arg], "--every") == 0) {
      every = atoi(next), ++arg;
    } else if (next && strcmp(argv[arg], "--png") == 0) {
      png = next, ++arg;
    } else if (next && strcmp(argv[arg], "--share") == 0) {
      share = atof(next), ++arg;
    } else {
      steps = 0; /* unknown: the usage line */
      break;
    }
  }
  /* 4 * 6 * (n-1)^3 indices must fit an int: n <= 400. */
  if (steps < 1 || every < 1 || share < 0.0 || share >= 1.0 || n < 2 || n > 400) {
    fprintf(stderr,
            "usage: insitu_minimal [--steps N >= 1] [--every K >= 1] [--png FILE] "
            "[--share S in [0, 1)] [--async] [--points P in [2, 400]] [--cpu]\n");
    return 2;
  }
  points = n * n * n;
  cells = 6 * (n - 1) * (n - 1) * (n - 1);
  x = malloc(sizeof(float) * points), y = malloc(sizeof(float) * points);
  z = malloc(sizeof(float) * points), t = malloc(sizeof(float) * points);
  dt = malloc(sizeof(float) * points);
  tets = malloc(sizeof(int) * 4 * (size_t)cells);
  if (!x || !y || !z || !t || !dt || !tets) {
    fprintf(stderr, "insitu_minimal: out of memory for %d points\n", points);
    return 1;
  }
  /* The mesh: a unit cube of (n-1)^3 cells, 6 tets each; a hot spot at a corner. */
  for (k = 0; k < n; ++k)
    for (j = 0; j < n; ++j)
      for (i = 0; i < n; ++i) {
        const int p = (k * n + j) * n + i;
        x[p] = (float)i / (n - 1);
        y[p] = (float)j / (n - 1);
        z[p] = (float)k / (n - 1);
        t[p] = (i < n / 4 && j < n / 4 && k < n / 4) ? 1.0f : 0.0f;
      }
  for (k = 0; k + 1 < n; ++k)
    for (j = 0; j + 1 < n; ++j)
      for (i = 0; i + 1 < n; ++i) {
        int corner[8], b, s, v;
        for (b = 0; b < 8; ++b)
          corner[b] = ((k + (b >> 2 & 1)) * n + (j + (b >> 1 & 1))) * n + (i + (b & 1));
        for (s = 0; s < 6; ++s, ++c)
          for (v = 0; v < 4; ++v) tets[4 * c + v] = corner[cut[s][v]];
      }

  if (pbvr_context_create(forceCpu ? PBVR_BACKEND_CPU : PBVR_BACKEND_AUTO, 0, &ctx) !=
      PBVR_STATUS_OK) {
    fprintf(stderr, "insitu_minimal: %s\n", pbvr_error_message(ctx));
    return 1;
  }
  {
    const double eye[3] = {2.2, 1.6, 2.6}, target[3] = {0.5, 0.5, 0.5}, up[3] = {0, 1, 0};
    pbvr_array ax = {x, PBVR_TYPE_FLOAT32, points, 0}, ay = {y, PBVR_TYPE_FLOAT32, points, 0};
    pbvr_array az = {z, PBVR_TYPE_FLOAT32, points, 0}, at = {t, PBVR_TYPE_FLOAT32, points, 0};
    pbvr_array ai = {tets, PBVR_TYPE_INT32, 4 * (int64_t)cells, 0};
    TRY(pbvr_backend_name(ctx, backend, sizeof backend));
    /* The solver on the GPU when pbvr renders there: the arrays it shares are
     * then the solver's device arrays, read where they are. */
    gpu = strcmp(backend, "cuda") == 0 && solver_gpu_available() &&
          solver_gpu_init(x, y, z, t, tets, points, cells);
    if (gpu) {
      ax.data = solver_gpu_x();
      ay.data = solver_gpu_y();
      az.data = solver_gpu_z();
      at.data = solver_gpu_field();
      ai.data = solver_gpu_tets();
    }
    if (gpu) solverMemory = solver_gpu_memory_used();
    TRY(pbvr_share_mesh(ctx, &ax, &ay, &az, &ai, cells));
    TRY(pbvr_share_field(ctx, "temperature", &at));
    TRY(pbvr_set_image_size(ctx, 640, 480));
    TRY(pbvr_set_particle_budget(ctx, 2e6));
    TRY(pbvr_set_camera(ctx, eye, target, up, 30.0));
    TRY(pbvr_set_time_budget(ctx, 0.0, share));
  }
  /* Phase 0: the solver alone; phase 1: the same steps with a frame every K. */
  for (phase = 0; phase < 2; ++phase) {
    const double phaseStart = seconds();
    for (step = 1; step <= steps; ++step) {
      if (gpu) {
        solver_gpu_exchange(); /* reads the field: may run beside the frame */
        if (inFlight) {        /* the frame reads the field until it completes */
          TRY(pbvr_frame_wait(ctx));
          inFlight = 0;
        }
        solver_gpu_apply(); /* writes the field */
      } else {
        memset(dt, 0, sizeof(float) * points);
        for (c = 0; c < cells; ++c) /* each edge of each tet exchanges heat */
          for (i = 0; i < 4; ++i)
            for (j = i + 1; j < 4; ++j) {
              const int a = tets[4 * c + i], b = tets[4 * c + j];
              const float flux = 0.01f * (t[b] - t[a]);
              dt[a] += flux;
              dt[b] -= flux;
            }
        for (i = 0; i < points; ++i) t[i] += dt[i];
      }
      if (phase == 1 && step % every == 0) {
        const double updateStart = seconds();
        double frameStart;
        int32_t due = 1;
        /* A share budget may say that a frame now would cost more than its
         * share: then the step neither updates nor renders. */
        TRY(pbvr_frame_due(ctx, &due));
        if (!due) {
          ++skipped;
          continue;
        }
        TRY(pbvr_update_field(ctx, "temperature"));
        frameStart = seconds();
        if (async) {
          TRY(pbvr_render_async(ctx, NULL)); /* the step is done: no event to wait for */
          inFlight = 1;
        } else {
          TRY(pbvr_render(ctx));
        }
        updateSeconds += frameStart - updateStart;
        renderSeconds += seconds() - frameStart;
        ++frames;
      }
    }
    if (inFlight) {
      TRY(pbvr_frame_wait(ctx));
      inFlight = 0;
    }
    *(phase == 0 ? &aloneSeconds : &coupledSeconds) = seconds() - phaseStart;
  }
  if (gpu) pbvrMemory = solver_gpu_memory_used() - solverMemory;
  TRY(pbvr_get_frame_stats(ctx, &stats));
  printf(
      "insitu_minimal: %d tets, %d steps, a frame every %d (%d frames, %d skipped by the "
      "budget, %s); solver on the %s, pbvr on %s\n",
      cells, steps, every, frames, skipped, async ? "asynchronous" : "synchronous",
      gpu ? "GPU" : "CPU", backend);
  printf("  solver alone       %8.3f ms a step (wall)\n", 1e3 * aloneSeconds / steps);
  printf("  solver with pbvr   %8.3f ms a step (wall)\n", 1e3 * coupledSeconds / steps);
  printf("  slowdown           %8.1f %% (the wall time's growth)\n",
         100.0 * (coupledSeconds / aloneSeconds - 1.0));
  printf("  pbvr_update_field  %8.3f ms a call\n", frames ? 1e3 * updateSeconds / frames : 0.0);
  printf("  pbvr_render%s %8.3f ms a call\n", async ? "_async" : "       ",
         frames ? 1e3 * renderSeconds / frames : 0.0);
  printf(
      "  last frame: %llu particles projected, bytes converted %llu, uploaded %llu, "
      "downloaded %llu\n",
      (unsigned long long)stats.particles_projected, (unsigned long long)stats.bytes_converted,
      (unsigned long long)stats.bytes_uploaded, (unsigned long long)stats.bytes_downloaded);
  if (gpu)
    printf("  pbvr's GPU memory  %8.1f MB beyond the solver's (%.1f bytes a tet; cudaMemGetInfo)\n",
           pbvrMemory / 1e6, pbvrMemory / cells);
  if (share > 0.0)
    printf(
        "  time budget %.0f%%: particle budget %llu, render %.3f ms, frame %.3f ms, last "
        "frame's share %.1f%%\n",
        100.0 * share, (unsigned long long)stats.particle_budget, stats.render_ms, stats.frame_ms,
        100.0 * stats.share);
  if (png) TRY(pbvr_write_png(ctx, png));
  if (gpu) solver_gpu_free();
  pbvr_context_destroy(ctx);
  free(x);
  free(y);
  free(z);
  free(t);
  free(dt);
  free(tets);
  return 0;
}
