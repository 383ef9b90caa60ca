/* insitu_minimal's solver on the GPU (solver_gpu.cu; solver_gpu_absent.c
 * without CUDA): the same diffusion step as the CPU loop, as CUDA kernels,
 * on arrays in GPU memory that pbvr then reads where they are. */
#ifndef INSITU_MINIMAL_SOLVER_GPU_H
#define INSITU_MINIMAL_SOLVER_GPU_H

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when a CUDA device is present (and the example was built with CUDA). */
int solver_gpu_available(void);
/* Copies the mesh and the field to the GPU: 1 on success. */
int solver_gpu_init(const float* x, const float* y, const float* z, const float* t, const int* tets,
                    int points, int cells);
/* One explicit diffusion step in two halves, on the solver's own stream:
 * the exchange reads the field (and may run beside a frame that reads it
 * too), the apply writes it and returns when the step is done. */
void solver_gpu_exchange(void);
void solver_gpu_apply(void);
/* The arrays in GPU memory (valid until solver_gpu_free). */
const float* solver_gpu_x(void);
const float* solver_gpu_y(void);
const float* solver_gpu_z(void);
const float* solver_gpu_field(void);
const int* solver_gpu_tets(void);
/* Bytes of the device's memory in use (cudaMemGetInfo): by every process. */
double solver_gpu_memory_used(void);
void solver_gpu_free(void);

#ifdef __cplusplus
}
#endif

#endif
