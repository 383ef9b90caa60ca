/* pbvr MPI in-situ C API test (pbvr/pbvr_mpi.h), C99, run under mpirun by
 * CTest: a box of 6x6x6 cubes (1,296 tets) with a radial field, cut into
 * ranks' parts two ways (contiguous slabs numbered by rank order, and every
 * size-th cube with its global ids given), rendered through the MPI context
 * and compared bit for bit on rank 0 with the frame a one-process pbvr.h
 * context renders of the whole mesh; then a field update, a bad mesh on one
 * rank (every rank fails, the context keeps its mesh), a bad argument on one
 * rank, and the PNG. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pbvr/pbvr.h"
#include "pbvr/pbvr_mpi.h"

#define N 6
#define CUBES (N * N * N)
#define POINTS ((N + 1) * (N + 1) * (N + 1))
#define WIDTH 64
#define HEIGHT 48

static int rank = 0, ranks = 1, failed = 0, checks = 0;

static void expect(int ok, const char* what) {
  ++checks;
  if (ok) return;
  ++failed;
  fprintf(stderr, "rank %d: FAILED: %s\n", rank, what);
}

/* The six tets of a cube around its diagonal 0-7 (corner bits x=1, y=2, z=4). */
static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

static float xyz[3][POINTS], field[POINTS];
static int32_t tets[CUBES * 6 * 4];

static int point(int x, int y, int z) {
  return (z * (N + 1) + y) * (N + 1) + x;
}

static void buildWhole(float shift) {
  for (int z = 0; z <= N; ++z)
    for (int y = 0; y <= N; ++y)
      for (int x = 0; x <= N; ++x) {
        const int p = point(x, y, z);
        xyz[0][p] = (float)x / N;
        xyz[1][p] = (float)y / N;
        xyz[2][p] = (float)z / N * 0.8f;
        const float dx = xyz[0][p] - 0.5f, dy = xyz[1][p] - 0.5f, dz = xyz[2][p] - 0.4f;
        field[p] = dx * dx + dy * dy + dz * dz + shift;
      }
  for (int c = 0; c < CUBES; ++c) {
    const int x = c % N, y = (c / N) % N, z = c / (N * N);
    for (int t = 0; t < 6; ++t)
      for (int k = 0; k < 4; ++k) {
        const int b = kTets[t][k];
        tets[(6 * c + t) * 4 + k] = point(x + (b & 1), y + ((b >> 1) & 1), z + ((b >> 2) & 1));
      }
  }
}

static pbvr_array floats(const float* data, int64_t count) {
  pbvr_array a = {data, PBVR_TYPE_FLOAT32, count, 0};
  return a;
}

/* The one-process frame of the whole mesh (rank 0). */
static void renderWhole(float* out) {
  pbvr_context ctx = 0;
  pbvr_array x = floats(xyz[0], POINTS), y = floats(xyz[1], POINTS), z = floats(xyz[2], POINTS);
  pbvr_array t = {tets, PBVR_TYPE_INT32, CUBES * 24, 0}, f = floats(field, POINTS);
  int ok = pbvr_context_create(PBVR_BACKEND_CPU, 0, &ctx) == PBVR_STATUS_OK &&
           pbvr_share_mesh(ctx, &x, &y, &z, &t, CUBES * 6) == PBVR_STATUS_OK &&
           pbvr_share_field(ctx, "r2", &f) == PBVR_STATUS_OK &&
           pbvr_set_image_size(ctx, WIDTH, HEIGHT) == PBVR_STATUS_OK &&
           pbvr_render(ctx) == PBVR_STATUS_OK &&
           pbvr_copy_image(ctx, out, WIDTH * HEIGHT * 4) == PBVR_STATUS_OK;
  expect(ok, "the one-process frame");
  if (!ok) fprintf(stderr, "  %s\n", pbvr_error_message(ctx));
  pbvr_context_destroy(ctx);
}

/* This rank's part: its cubes' tets, its points renumbered, their field. */
struct Part {
  float xyz[3][POINTS], field[POINTS];
  int32_t tets[CUBES * 24];
  int64_t ids[CUBES * 6];
  int32_t global[POINTS];
  int cells, points;
};
static struct Part part;

static void cut(int scattered) {
  int local[POINTS];
  for (int p = 0; p < POINTS; ++p) local[p] = -1;
  part.cells = part.points = 0;
  for (int c = 0; c < CUBES; ++c) {
    const int mine = scattered ? c % ranks == rank : (long)c * ranks / CUBES == rank;
    if (!mine) continue;
    for (int t = 0; t < 6; ++t) {
      part.ids[part.cells] = 6 * c + t;
      for (int k = 0; k < 4; ++k) {
        const int p = tets[(6 * c + t) * 4 + k];
        if (local[p] < 0) {
          local[p] = part.points;
          part.global[part.points] = p;
          for (int d = 0; d < 3; ++d) part.xyz[d][part.points] = xyz[d][p];
          part.field[part.points] = field[p];
          ++part.points;
        }
        part.tets[part.cells * 4 + k] = local[p];
      }
      ++part.cells;
    }
  }
}

static pbvr_status sharePart(pbvr_mpi_context ctx, int withIds) {
  pbvr_array x = floats(part.xyz[0], part.points), y = floats(part.xyz[1], part.points);
  pbvr_array z = floats(part.xyz[2], part.points);
  pbvr_array t = {part.tets, PBVR_TYPE_INT32, part.cells * 4, 0};
  pbvr_array ids = {part.ids, PBVR_TYPE_INT64, part.cells, 0};
  return pbvr_mpi_share_mesh(ctx, &x, &y, &z, &t, part.cells, withIds ? &ids : NULL);
}

/* Rank 0: the MPI context's frame equals `expected`, bit for bit. */
static void compare(pbvr_mpi_context ctx, const float* expected, const char* what) {
  static float image[WIDTH * HEIGHT * 4];
  const pbvr_status status = pbvr_mpi_copy_image(ctx, image, WIDTH * HEIGHT * 4);
  expect(status == PBVR_STATUS_OK, what);
  if (rank == 0) expect(memcmp(image, expected, sizeof image) == 0, what);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  static float expected[WIDTH * HEIGHT * 4], updated[WIDTH * HEIGHT * 4];
  buildWhole(0.0f);
  if (rank == 0) renderWhole(expected);
  buildWhole(0.25f);
  if (rank == 0) renderWhole(updated);
  buildWhole(0.0f);

  for (int scattered = 0; scattered <= 1; ++scattered) {
    cut(scattered);
    pbvr_mpi_context ctx = 0;
    expect(pbvr_mpi_context_create(PBVR_BACKEND_CPU, (int32_t)MPI_Comm_c2f(MPI_COMM_WORLD), &ctx) ==
               PBVR_STATUS_OK,
           "pbvr_mpi_context_create");
    pbvr_array f = floats(part.field, part.points);
    expect(sharePart(ctx, scattered) == PBVR_STATUS_OK, "pbvr_mpi_share_mesh");
    expect(pbvr_mpi_share_field(ctx, "r2", &f) == PBVR_STATUS_OK, "pbvr_mpi_share_field");
    expect(pbvr_mpi_set_image_size(ctx, WIDTH, HEIGHT) == PBVR_STATUS_OK, "image size");
    expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "pbvr_mpi_render");
    compare(ctx, expected, scattered ? "scattered parts, global ids given" : "slabs, ids by rank");

    /* The solver writes new values into its array and says so. */
    for (int p = 0; p < part.points; ++p) part.field[p] += 0.25f;
    expect(pbvr_mpi_update_field(ctx, "r2") == PBVR_STATUS_OK, "pbvr_mpi_update_field");
    expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render after the update");
    compare(ctx, updated, "after a field update");
    for (int p = 0; p < part.points; ++p) part.field[p] = field[part.global[p]];
    expect(pbvr_mpi_update_field(ctx, "r2") == PBVR_STATUS_OK, "the update back");
    expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render after the update back");
    compare(ctx, expected, "after the update back");

    if (scattered == 0) {
      /* A tet index out of range on the last rank only: every rank fails
       * (that rank says why), and the context renders its previous mesh. */
      const int bad = ranks - 1;
      const int32_t saved = part.tets[0];
      if (rank == bad) part.tets[0] = part.points + 5;
      const pbvr_status status = sharePart(ctx, 0);
      part.tets[0] = saved;
      expect(status == (rank == bad ? PBVR_STATUS_INVALID_MESH : PBVR_STATUS_MPI_ERROR),
             "a bad mesh on one rank fails on every rank");
      if (rank == bad) {
        expect(strstr(pbvr_mpi_error_message(ctx), "refers to point") != NULL, "names it");
      }
      expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render after the failed share");
      compare(ctx, expected, "the previous mesh after a failed share");
      /* A null field array on rank 0 only. */
      const pbvr_status nullField = pbvr_mpi_share_field(ctx, "r2", rank == 0 ? NULL : &f);
      expect(nullField == (rank == 0 ? PBVR_STATUS_INVALID_ARGUMENT : PBVR_STATUS_MPI_ERROR),
             "a null array on one rank fails on every rank");
      expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render after the failed field");
      compare(ctx, expected, "the field after a failed share");
      char path[64];
      snprintf(path, sizeof path, "insitu_mpi_%d.png", ranks);
      expect(pbvr_mpi_write_png(ctx, path) == PBVR_STATUS_OK, "pbvr_mpi_write_png");
      int64_t cells = 0;
      uint64_t emitted = 0;
      expect(pbvr_mpi_frame_counts(ctx, &cells, &emitted) == PBVR_STATUS_OK && cells == CUBES * 6 &&
                 emitted > 0,
             "the whole mesh's cells and particles");
    }
    expect(pbvr_mpi_context_destroy(ctx) == PBVR_STATUS_OK, "destroy");
  }
  expect(pbvr_mpi_context_destroy(12345) == PBVR_STATUS_INVALID_HANDLE, "a made-up handle");

  int counts[2] = {checks, failed}, total[2] = {0, 0};
  MPI_Reduce(counts, total, 2, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0)
    printf("pbvr MPI in-situ C API, %d ranks: %d checks, %d failed\n", ranks, total[0], total[1]);
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed == 0 ? 0 : 1;
}
