// pbvr: owners of the CUDA runtime's streams and events.
//
// Move-only; created by the functions below, which throw pbvr::CudaError
// (cuda_check.hpp), and released by their destructors, which never throw: a
// constructor that fails half-way releases what it already made. A
// destructor ignores the status of the release (as DeviceBuffer does): it
// cannot report it, at process exit the runtime may already be unloading,
// and a fault of the device has been reported by the call that met it.
#pragma once

#include <cuda_runtime.h>

#include <utility>

#include "cuda/cuda_check.hpp"

namespace pbvr::detail {

/// Owns one opaque handle of the runtime, given back with `destroy`
/// (cudaStreamDestroy, cudaEventDestroy). Default-constructed or moved
/// from, it holds none (nullptr).
template <typename Handle, auto destroy>
class UniqueCudaHandle {
 public:
  UniqueCudaHandle() = default;
  explicit UniqueCudaHandle(Handle handle) noexcept : handle_(handle) {}
  UniqueCudaHandle(const UniqueCudaHandle&) = delete;
  UniqueCudaHandle& operator=(const UniqueCudaHandle&) = delete;
  UniqueCudaHandle(UniqueCudaHandle&& other) noexcept
      : handle_(std::exchange(other.handle_, nullptr)) {}
  UniqueCudaHandle& operator=(UniqueCudaHandle&& other) noexcept {
    if (this != &other) {
      release();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  ~UniqueCudaHandle() { release(); }

  Handle get() const noexcept { return handle_; }

 private:
  void release() noexcept {
    if (handle_ != nullptr) destroy(handle_);  // status ignored: see the file comment
    handle_ = nullptr;
  }

  Handle handle_ = nullptr;
};

using CudaStream = UniqueCudaHandle<cudaStream_t, cudaStreamDestroy>;
using CudaEvent = UniqueCudaHandle<cudaEvent_t, cudaEventDestroy>;

/// cudaStreamCreateWithPriority(flags, priority).
inline CudaStream createStream(unsigned int flags, int priority) {
  cudaStream_t stream = nullptr;
  PBVR_CUDA_CHECK(cudaStreamCreateWithPriority(&stream, flags, priority));
  return CudaStream(stream);
}

/// cudaEventCreateWithFlags: by default flags 0, so it can time.
inline CudaEvent createEvent(unsigned int flags = cudaEventDefault) {
  cudaEvent_t event = nullptr;
  PBVR_CUDA_CHECK(cudaEventCreateWithFlags(&event, flags));
  return CudaEvent(event);
}

}  // namespace pbvr::detail
