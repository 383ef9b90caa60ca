/* insitu_minimal: a stand-in solver coupled to pbvr through the C API.
 *
 * It advances a diffusing field on a tet mesh (explicit steps of the graph
 * Laplacian over the tets' edges) and renders it every K steps. The mesh and
 * the field are shared once, in place (float32 arrays and int32 tets: no
 * copy); after each solver step that is rendered, pbvr_update_field tells pbvr
 * the values changed.
 *
 * Usage: insitu_minimal [--steps N] [--every K] [--png FILE] [--share S] [--cpu]
 * (defaults 200 steps, a frame every 20, no PNG, no time budget). With a GPU
 * (and a CUDA build) the solver's step runs as CUDA kernels on arrays in GPU
 * memory, which pbvr reads in place; --cpu keeps both on the CPU. --share S
 * gives the renderer a time budget of S (0 < S < 1) of the wall time.
 * Prints the solver's and the renderer's times and exits 0. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pbvr/pbvr.h"
#include "solver_gpu.h"

#define N 33 /* points per axis */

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
  int steps = 200, every = 20, forceCpu = 0, gpu = 0, arg;
  const char* png = NULL;
  double share = 0.0;
  const int points = N * N * N, cells = 6 * (N - 1) * (N - 1) * (N - 1);
  float *x = malloc(sizeof(float) * points), *y = malloc(sizeof(float) * points);
  float *z = malloc(sizeof(float) * points), *t = malloc(sizeof(float) * points);
  float* dt = malloc(sizeof(float) * points);
  int* tets = malloc(sizeof(int) * 4 * (size_t)cells);
  pbvr_context ctx = 0;
  pbvr_frame_stats stats;
  double solverSeconds = 0.0, updateSeconds = 0.0, renderSeconds = 0.0;
  int i, j, k, c = 0, step, frames = 0;
  char backend[16];
  for (arg = 1; arg < argc; ++arg) {
    const char* next = arg + 1 < argc ? argv[arg + 1] : NULL;
    if (strcmp(argv[arg], "--cpu") == 0) {
      forceCpu = 1;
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
  if (!x || !y || !z || !t || !dt || !tets || steps < 1 || every < 1 || share < 0.0 ||
      share >= 1.0) {
    fprintf(stderr,
            "usage: insitu_minimal [--steps N >= 1] [--every K >= 1] [--png FILE] "
            "[--share S in [0, 1)] [--cpu]\n");
    return 2;
  }
  /* The mesh: a unit cube of (N-1)^3 cells, 6 tets each; a hot spot at a corner. */
  for (k = 0; k < N; ++k)
    for (j = 0; j < N; ++j)
      for (i = 0; i < N; ++i) {
        const int p = (k * N + j) * N + i;
        x[p] = (float)i / (N - 1);
        y[p] = (float)j / (N - 1);
        z[p] = (float)k / (N - 1);
        t[p] = (i < N / 4 && j < N / 4 && k < N / 4) ? 1.0f : 0.0f;
      }
  for (k = 0; k + 1 < N; ++k)
    for (j = 0; j + 1 < N; ++j)
      for (i = 0; i + 1 < N; ++i) {
        int corner[8], b, s, v;
        for (b = 0; b < 8; ++b)
          corner[b] = ((k + (b >> 2 & 1)) * N + (j + (b >> 1 & 1))) * N + (i + (b & 1));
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
    TRY(pbvr_share_mesh(ctx, &ax, &ay, &az, &ai, cells));
    TRY(pbvr_share_field(ctx, "temperature", &at));
    TRY(pbvr_set_image_size(ctx, 640, 480));
    TRY(pbvr_set_particle_budget(ctx, 2e6));
    TRY(pbvr_set_camera(ctx, eye, target, up, 30.0));
    TRY(pbvr_set_time_budget(ctx, 0.0, share));
  }
  for (step = 1; step <= steps; ++step) {
    const double start = seconds();
    if (gpu) {
      solver_gpu_step();
      solverSeconds += seconds() - start;
      goto stepped;
    }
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
    solverSeconds += seconds() - start;
  stepped:
    if (step % every == 0) {
      const double updateStart = seconds();
      double frameStart;
      TRY(pbvr_update_field(ctx, "temperature"));
      frameStart = seconds();
      TRY(pbvr_render(ctx));
      updateSeconds += frameStart - updateStart;
      renderSeconds += seconds() - frameStart;
      ++frames;
    }
  }
  TRY(pbvr_get_frame_stats(ctx, &stats));
  printf(
      "insitu_minimal: %d tets, %d steps, a frame every %d (%d frames); solver on the %s, "
      "pbvr on %s\n",
      cells, steps, every, frames, gpu ? "GPU" : "CPU", backend);
  printf("  solver step        %8.3f ms\n", 1e3 * solverSeconds / steps);
  printf("  pbvr_update_field  %8.3f ms\n", frames ? 1e3 * updateSeconds / frames : 0.0);
  printf("  pbvr_render        %8.3f ms\n", frames ? 1e3 * renderSeconds / frames : 0.0);
  printf("  slowdown           %8.1f %% (pbvr's time / the solver's)\n",
         100.0 * (updateSeconds + renderSeconds) / solverSeconds);
  printf(
      "  last frame: %llu particles projected, bytes converted %llu, uploaded %llu, "
      "downloaded %llu\n",
      (unsigned long long)stats.particles_projected, (unsigned long long)stats.bytes_converted,
      (unsigned long long)stats.bytes_uploaded, (unsigned long long)stats.bytes_downloaded);
  if (share > 0.0)
    printf("  time budget %.0f%%: particle budget %llu, render %.3f ms, achieved share %.1f%%\n",
           100.0 * share, (unsigned long long)stats.particle_budget, stats.render_ms,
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
