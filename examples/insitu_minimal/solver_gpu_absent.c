/* insitu_minimal built without CUDA: no GPU solver. */
#include <stddef.h>

#include "solver_gpu.h"

int solver_gpu_available(void) {
  return 0;
}
int solver_gpu_init(const float* x, const float* y, const float* z, const float* t, const int* tets,
                    int points, int cells) {
  (void)x, (void)y, (void)z, (void)t, (void)tets, (void)points, (void)cells;
  return 0;
}
void solver_gpu_exchange(void) {}
void solver_gpu_apply(void) {}
const float* solver_gpu_x(void) {
  return NULL;
}
const float* solver_gpu_y(void) {
  return NULL;
}
const float* solver_gpu_z(void) {
  return NULL;
}
const float* solver_gpu_field(void) {
  return NULL;
}
const int* solver_gpu_tets(void) {
  return NULL;
}
double solver_gpu_memory_used(void) {
  return 0.0;
}
void solver_gpu_free(void) {}
