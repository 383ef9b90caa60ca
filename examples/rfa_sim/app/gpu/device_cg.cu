#include <cmath>
#include <cstdio>
#include <string>

#include "device_cg.hpp"

namespace rfa::gpu {
namespace {

constexpr int kThreads = 256;
constexpr int kMaxBlocks = 1024;  // partials per quantity: the final sum's length

int blocksFor(int n) {
  return std::max(1, std::min(kMaxBlocks, (n + kThreads - 1) / kThreads));
}

// Sums the block's pairs (first, second) in shared memory, in a fixed tree
// order; thread 0 gets the sums.
__device__ void treeSum(double& first, double& second) {
  __shared__ double a[kThreads], b[kThreads];
  a[threadIdx.x] = first;
  b[threadIdx.x] = second;
  __syncthreads();
  for (int half = kThreads / 2; half > 0; half /= 2) {
    if (threadIdx.x < half) {
      a[threadIdx.x] += a[threadIdx.x + half];
      b[threadIdx.x] += b[threadIdx.x + half];
    }
    __syncthreads();
  }
  first = a[0];
  second = b[0];
}

// Each block's two sums into partials[block] and partials[blocks + block].
__device__ void blockSum(double first, double second, double* partials, int blocks) {
  treeSum(first, second);
  if (threadIdx.x == 0) {
    partials[blockIdx.x] = first;
    partials[blocks + blockIdx.x] = second;
  }
}

__global__ void dotKernel(const double* x, const double* y, int n, double* partials) {
  double sum = 0.0;
  for (int i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x)
    sum += x[i] * y[i];
  blockSum(sum, 0.0, partials, gridDim.x);
}

// r = b - r (r holds a x), z = D^-1 r, p = z; partials: b.b, r.z.
__global__ void startKernel(const double* b, double* r, double* z, double* p,
                            const double* inverseDiagonal, int n, double* partials) {
  double rz = 0.0, bb = 0.0;
  for (int i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x) {
    const double residual = b[i] - r[i];
    const double preconditioned = inverseDiagonal[i] * residual;
    r[i] = residual;
    z[i] = preconditioned;
    p[i] = preconditioned;
    rz += residual * preconditioned;
    bb += b[i] * b[i];
  }
  blockSum(bb, rz, partials, gridDim.x);
}

// x += alpha p, r -= alpha q, z = D^-1 r; partials: r.r, r.z.
__global__ void updateKernel(double alpha, const double* p, const double* q, double* x, double* r,
                             double* z, const double* inverseDiagonal, int n, double* partials) {
  double rr = 0.0, rz = 0.0;
  for (int i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x) {
    x[i] += alpha * p[i];
    const double residual = r[i] - alpha * q[i];
    const double preconditioned = inverseDiagonal[i] * residual;
    r[i] = residual;
    z[i] = preconditioned;
    rr += residual * residual;
    rz += residual * preconditioned;
  }
  blockSum(rr, rz, partials, gridDim.x);
}

__global__ void directionKernel(double beta, const double* z, double* p, int n) {
  for (int i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x)
    p[i] = z[i] + beta * p[i];
}

// One block: the partials' two sums, in index order per thread, then the tree.
__global__ void finishKernel(const double* partials, int blocks, double* results) {
  double first = 0.0, second = 0.0;
  for (int i = threadIdx.x; i < blocks; i += blockDim.x) {
    first += partials[i];
    second += partials[blocks + i];
  }
  treeSum(first, second);
  if (threadIdx.x == 0) {
    results[0] = first;
    results[1] = second;
  }
}

__global__ void inverseDiagonalKernel(const int* rowStart, const int* columns, const double* values,
                                      int rows, double* inverse) {
  const int row = blockIdx.x * blockDim.x + threadIdx.x;
  if (row >= rows) return;
  double diagonal = 0.0;
  for (int k = rowStart[row]; k < rowStart[row + 1]; ++k)
    if (columns[k] == row) diagonal = values[k];
  inverse[row] = diagonal != 0.0 ? 1.0 / diagonal : 1.0;
}

}  // namespace

DeviceMatrix::DeviceMatrix(const CsrMatrix& matrix)
    : rows_(matrix.rows),
      rowStart_(matrix.rowStart),
      columns_(matrix.columns),
      values_(matrix.values),
      inverseDiagonal_(static_cast<std::size_t>(matrix.rows)) {
  check(cusparseCreateCsr(&descriptor_, rows_, rows_, static_cast<int64_t>(matrix.values.size()),
                          rowStart_.data(), columns_.data(), values_.data(), CUSPARSE_INDEX_32I,
                          CUSPARSE_INDEX_32I, CUSPARSE_INDEX_BASE_ZERO, CUDA_R_64F),
        "cusparseCreateCsr");
  inverseDiagonalKernel<<<(rows_ + kThreads - 1) / kThreads, kThreads>>>(
      rowStart_.data(), columns_.data(), values_.data(), rows_, inverseDiagonal_.data());
  check(cudaDeviceSynchronize(), "the inverse diagonal");
}

DeviceMatrix::~DeviceMatrix() {
  cusparseDestroySpMat(descriptor_);
}

DeviceCg::DeviceCg(cudaStream_t stream) : stream_(stream), results_(2) {
  check(cusparseCreate(&handle_), "cusparseCreate");
  if (cusparseSetStream(handle_, stream_) != CUSPARSE_STATUS_SUCCESS ||
      cudaMallocHost(&pinned_, 2 * sizeof(double)) != cudaSuccess) {
    cusparseDestroy(handle_);
    throw std::runtime_error("cusparseSetStream or cudaMallocHost failed");
  }
}

DeviceCg::~DeviceCg() {
  cudaFreeHost(pinned_);
  cusparseDestroy(handle_);
}

void DeviceCg::reserve(int n) {
  if (n <= capacity_) return;
  r_ = DeviceArray<double>(n);
  z_ = DeviceArray<double>(n);
  p_ = DeviceArray<double>(n);
  q_ = DeviceArray<double>(n);
  partials_ = DeviceArray<double>(2 * kMaxBlocks);
  capacity_ = n;
}

void DeviceCg::multiply(const DeviceMatrix& a, const double* x, double* y) {
  cusparseDnVecDescr_t in = nullptr, out = nullptr;
  check(cusparseCreateDnVec(&in, a.rows(), const_cast<double*>(x), CUDA_R_64F),
        "cusparseCreateDnVec");
  if (cusparseCreateDnVec(&out, a.rows(), y, CUDA_R_64F) != CUSPARSE_STATUS_SUCCESS) {
    cusparseDestroyDnVec(in);
    throw std::runtime_error("cusparseCreateDnVec failed");
  }
  const double one = 1.0, zero = 0.0;
  // ALG2: the same bits every run (ALG1 may split rows differently).
  std::size_t bytes = 0;
  cusparseStatus_t status =
      cusparseSpMV_bufferSize(handle_, CUSPARSE_OPERATION_NON_TRANSPOSE, &one, a.descriptor(), in,
                              &zero, out, CUDA_R_64F, CUSPARSE_SPMV_CSR_ALG2, &bytes);
  if (status == CUSPARSE_STATUS_SUCCESS && bytes > spmvBuffer_.size())
    spmvBuffer_ = DeviceArray<unsigned char>(bytes);
  if (status == CUSPARSE_STATUS_SUCCESS)
    status = cusparseSpMV(handle_, CUSPARSE_OPERATION_NON_TRANSPOSE, &one, a.descriptor(), in,
                          &zero, out, CUDA_R_64F, CUSPARSE_SPMV_CSR_ALG2, spmvBuffer_.data());
  cusparseDestroyDnVec(in);
  cusparseDestroyDnVec(out);
  check(status, "cusparseSpMV");
}

void DeviceCg::readResults(double* first, double* second) {
  check(cudaMemcpyAsync(pinned_, results_.data(), 2 * sizeof(double), cudaMemcpyDeviceToHost,
                        stream_),
        "cudaMemcpyAsync");
  check(cudaStreamSynchronize(stream_), "the CG kernels");
  *first = pinned_[0];
  if (second) *second = pinned_[1];
}

double DeviceCg::dot(const double* x, const double* y, int n) {
  reserve(n);
  const int blocks = blocksFor(n);
  dotKernel<<<blocks, kThreads, 0, stream_>>>(x, y, n, partials_.data());
  finishKernel<<<1, kThreads, 0, stream_>>>(partials_.data(), blocks, results_.data());
  double value = 0.0;
  readResults(&value, nullptr);
  return value;
}

SolveReport DeviceCg::solve(const DeviceMatrix& a, const double* b, double* x, double tolerance,
                            int maxIterations) {
  const int n = a.rows();
  reserve(n);
  const int blocks = blocksFor(n);
  multiply(a, x, r_.data());
  startKernel<<<blocks, kThreads, 0, stream_>>>(b, r_.data(), z_.data(), p_.data(),
                                                a.inverseDiagonal(), n, partials_.data());
  finishKernel<<<1, kThreads, 0, stream_>>>(partials_.data(), blocks, results_.data());
  double bb = 0.0, rz = 0.0;
  readResults(&bb, &rz);
  const double bNorm = std::sqrt(bb);
  SolveReport report;
  if (bNorm == 0.0) {  // b = 0: x = 0 solves it
    check(cudaMemsetAsync(x, 0, sizeof(double) * n, stream_), "cudaMemsetAsync");
    return report;
  }
  double rr = dot(r_.data(), r_.data(), n);
  report.relativeResidual = std::sqrt(rr) / bNorm;
  while (report.relativeResidual > tolerance) {
    if (report.iterations == maxIterations || !std::isfinite(report.relativeResidual))
      throw SolverDivergedError("GPU CG: relative residual " +
                                std::to_string(report.relativeResidual) + " after " +
                                std::to_string(report.iterations) + " iterations (tolerance " +
                                std::to_string(tolerance) + ")");
    multiply(a, p_.data(), q_.data());
    const double alpha = rz / dot(p_.data(), q_.data(), n);
    updateKernel<<<blocks, kThreads, 0, stream_>>>(alpha, p_.data(), q_.data(), x, r_.data(),
                                                   z_.data(), a.inverseDiagonal(), n,
                                                   partials_.data());
    finishKernel<<<1, kThreads, 0, stream_>>>(partials_.data(), blocks, results_.data());
    double rzNext = 0.0;
    readResults(&rr, &rzNext);
    directionKernel<<<blocks, kThreads, 0, stream_>>>(rzNext / rz, z_.data(), p_.data(), n);
    rz = rzNext;
    ++report.iterations;
    report.relativeResidual = std::sqrt(rr) / bNorm;
  }
  return report;
}

SolveReport GpuCg::solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                         double relativeTolerance, int maxIterations) {
  if (x.empty()) x.assign(static_cast<std::size_t>(a.rows), 0.0);
  const DeviceMatrix matrix(a);
  const DeviceArray<double> rhs(b);
  DeviceArray<double> solution(x);
  const SolveReport report =
      cg_.solve(matrix, rhs.data(), solution.data(), relativeTolerance, maxIterations);
  x = solution.download();
  return report;
}

}  // namespace rfa::gpu
