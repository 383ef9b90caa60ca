/* pbvr: the C API of the in-situ context over MPI ranks (pbvr_mpi;
 * pbvr/mpi_insitu.hpp). Each rank of the solver shares its own subdomain;
 * every call is collective over the communicator (every rank calls it, in
 * the same order); rank 0 receives the whole image.
 *
 *   pbvr_mpi_context ctx;
 *   pbvr_mpi_context_create(PBVR_BACKEND_AUTO, MPI_Comm_c2f(comm), &ctx);
 *   pbvr_mpi_share_mesh(ctx, &x, &y, &z, &tets, cells, &global_ids);
 *   pbvr_mpi_share_field(ctx, "T", &t);
 *   for (step...) { advance(t); pbvr_mpi_update_field(ctx, "T");
 *                   pbvr_mpi_render(ctx); pbvr_mpi_write_png(ctx, "t.png"); }
 *   pbvr_mpi_context_destroy(ctx);
 *
 * The communicator travels as its Fortran handle (MPI_Comm_c2f in C; a
 * Fortran program passes its integer communicator), so that this header
 * needs no mpi.h. Arrays are host memory, under pbvr.h's lifetime rule.
 * Statuses and messages are pbvr.h's; PBVR_STATUS_MPI_ERROR says the call
 * failed on another rank (that rank's message says why). */
#ifndef PBVR_PBVR_MPI_H
#define PBVR_PBVR_MPI_H

#include "pbvr/pbvr.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef uint64_t pbvr_mpi_context;

/* Collective over the communicator (duplicated: pbvr's messages never meet
 * the solver's). backend: a pbvr_backend (a CUDA rank renders on its
 * node-local rank % device count). */
pbvr_status pbvr_mpi_context_create(int32_t backend, int32_t fortran_comm, pbvr_mpi_context* out);
pbvr_status pbvr_mpi_context_destroy(pbvr_mpi_context ctx);
const char* pbvr_mpi_error_message(pbvr_mpi_context ctx);

/* This rank's points, tets (as pbvr_share_mesh) and the global id of each of
 * its cells (cell_count int64 or int32 values), or NULL: rank r's cells are
 * numbered after rank r - 1's. Every rank needs at least one cell. */
pbvr_status pbvr_mpi_share_mesh(pbvr_mpi_context ctx, const pbvr_array* x, const pbvr_array* y,
                                const pbvr_array* z, const pbvr_array* tets, int64_t cell_count,
                                const pbvr_array* cell_ids);
pbvr_status pbvr_mpi_share_field(pbvr_mpi_context ctx, const char* name, const pbvr_array* values);
pbvr_status pbvr_mpi_update_field(pbvr_mpi_context ctx, const char* name);
pbvr_status pbvr_mpi_select_field(pbvr_mpi_context ctx, const char* name);

pbvr_status pbvr_mpi_set_image_size(pbvr_mpi_context ctx, int32_t width, int32_t height);
pbvr_status pbvr_mpi_set_particle_budget(pbvr_mpi_context ctx, double particles);
/* As pbvr_set_camera and pbvr_set_transfer_function; until set, the whole
 * mesh framed from +z and the rainbow preset over the field's whole range. */
pbvr_status pbvr_mpi_set_camera(pbvr_mpi_context ctx, const double eye[3], const double target[3],
                                const double up[3], double fov_y_degrees);
pbvr_status pbvr_mpi_set_transfer_function(pbvr_mpi_context ctx, const float* rgba, int32_t entries,
                                           float range_min, float range_max);

/* A frame of every rank's cells, composited by depth: bit-identical to the
 * frame one process renders of the whole mesh with the same cell ids. */
pbvr_status pbvr_mpi_render(pbvr_mpi_context ctx);
/* The last frame on rank 0: its size, a copy (width * height RGBA floats,
 * row 0 at the top), a PNG. Collective (the ranks send their pixels); the
 * other ranks pass what they like (NULL) and get nothing. */
pbvr_status pbvr_mpi_image_size(pbvr_mpi_context ctx, int32_t* width, int32_t* height);
pbvr_status pbvr_mpi_copy_image(pbvr_mpi_context ctx, float* rgba, int64_t capacity);
pbvr_status pbvr_mpi_write_png(pbvr_mpi_context ctx, const char* path);
/* The whole mesh's cells, and the last frame's particles summed over the
 * ranks (on every rank). */
pbvr_status pbvr_mpi_frame_counts(pbvr_mpi_context ctx, int64_t* cells,
                                  uint64_t* particles_emitted);

#ifdef __cplusplus
}
#endif

#endif /* PBVR_PBVR_MPI_H */
