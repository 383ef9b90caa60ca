// RFA_HD: functions the CPU model and the CUDA kernels of app/ share (one
// formula, compiled for both).
#pragma once

#if defined(__CUDACC__)
#define RFA_HD __host__ __device__ inline
#else
#define RFA_HD inline
#endif
