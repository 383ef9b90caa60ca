// Jacobi-preconditioned conjugate gradients on the GPU: cuSPARSE multiplies
// (CSR, the deterministic SpMV algorithm), the project's own kernels do the
// vector updates and the dot products. The dots reduce in a fixed order
// (block partials, then one block), so a solve gives the same bits every run.
// cuBLAS is not used: two dot products do not justify its 600 MB of
// libraries on the machine that runs this.
#pragma once

#include <cuda_runtime.h>
#include <cusparse.h>

#include <vector>

#include "device_array.hpp"
#include "rfa/csr.hpp"
#include "rfa/linear_solver.hpp"

namespace rfa::gpu {

/// A CSR matrix in GPU memory with its cuSPARSE descriptor and inverse diagonal.
class DeviceMatrix {
 public:
  explicit DeviceMatrix(const CsrMatrix& matrix);
  ~DeviceMatrix();
  DeviceMatrix(const DeviceMatrix&) = delete;
  DeviceMatrix& operator=(const DeviceMatrix&) = delete;

  int rows() const { return rows_; }
  cusparseSpMatDescr_t descriptor() const { return descriptor_; }
  const double* inverseDiagonal() const { return inverseDiagonal_.data(); }

 private:
  int rows_ = 0;
  DeviceArray<int> rowStart_, columns_;
  DeviceArray<double> values_, inverseDiagonal_;
  cusparseSpMatDescr_t descriptor_ = nullptr;
};

/// The solver's handle, stream, work vectors and reduction buffers.
class DeviceCg {
 public:
  /// Work goes to `stream` (the solver's own).
  explicit DeviceCg(cudaStream_t stream);
  ~DeviceCg();
  DeviceCg(const DeviceCg&) = delete;
  DeviceCg& operator=(const DeviceCg&) = delete;

  /// y = a x (device vectors of a.rows()).
  void multiply(const DeviceMatrix& a, const double* x, double* y);
  /// Solves a x = b from the x given, to |b - a x| <= tolerance |b|.
  /// Throws SolverDivergedError after maxIterations.
  SolveReport solve(const DeviceMatrix& a, const double* b, double* x, double tolerance,
                    int maxIterations);
  /// Dot products of device vectors, in a fixed order.
  double dot(const double* x, const double* y, int n);
  cudaStream_t stream() const { return stream_; }

 private:
  void reserve(int n);
  /// The reduction's two results, copied to the host (the one synchronisation).
  void readResults(double* first, double* second);

  cudaStream_t stream_;
  cusparseHandle_t handle_ = nullptr;
  DeviceArray<double> r_, z_, p_, q_, partials_, results_;
  DeviceArray<unsigned char> spmvBuffer_;
  double* pinned_ = nullptr;  // 2 doubles of page-locked memory for the results
  int capacity_ = 0;
};

/// LinearSolver on host vectors (the potential's one solve): uploads A and
/// b, solves on the GPU, downloads x.
class GpuCg : public LinearSolver {
 public:
  explicit GpuCg(cudaStream_t stream) : cg_(stream) {}
  SolveReport solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                    double relativeTolerance, int maxIterations) override;
  std::string name() const override { return "GPU Jacobi-PCG (cuSPARSE SpMV)"; }

 private:
  DeviceCg cg_;
};

}  // namespace rfa::gpu
