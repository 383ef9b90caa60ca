// pbvr: page-locked host memory owned on the host side: a grow-only buffer
// the device copies into at full speed, and an array mapped into the
// device's address space. Move-only; their destructors never throw (they
// ignore the release's status, as DeviceBuffer does).
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <utility>

#include "cuda/cuda_check.hpp"

namespace pbvr::detail {

/// Pinned host memory (cudaMallocHost), grow-only like DeviceBuffer.
template <typename T>
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  PinnedBuffer(PinnedBuffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), capacity_(std::exchange(other.capacity_, 0)) {}
  PinnedBuffer& operator=(PinnedBuffer&& other) noexcept {
    if (this != &other) {
      if (data_ != nullptr) cudaFreeHost(data_);  // a move must not throw
      data_ = std::exchange(other.data_, nullptr);
      capacity_ = std::exchange(other.capacity_, 0);
    }
    return *this;
  }
  ~PinnedBuffer() {
    if (data_ != nullptr) cudaFreeHost(data_);  // a destructor must not throw
  }

  /// Makes room for `count` elements; the contents are undefined after
  /// growth. Returns false, holding nothing, when the runtime cannot
  /// allocate them (its error cleared), so that the caller can say what
  /// needed the memory; throws CudaError when freeing the old memory fails.
  [[nodiscard]] bool tryReserve(std::size_t count) {
    if (count <= capacity_) return true;
    if (data_ != nullptr) PBVR_CUDA_CHECK(cudaFreeHost(data_));
    data_ = nullptr;
    capacity_ = 0;
    if (cudaMallocHost(&data_, count * sizeof(T)) != cudaSuccess) {
      cudaGetLastError();
      data_ = nullptr;
      return false;
    }
    capacity_ = count;
    return true;
  }

  std::size_t capacity() const { return capacity_; }
  T* data() { return data_; }
  const T* data() const { return data_; }

 private:
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

/// `count` elements of pinned host memory mapped into the device's address
/// space (cudaHostAllocMapped): kernels write them through device(), and
/// the host reads them through host() once the stream has synchronized,
/// with no copy of their own.
template <typename T>
class MappedHostArray {
 public:
  MappedHostArray() = default;
  explicit MappedHostArray(std::size_t count) {
    PBVR_CUDA_CHECK(cudaHostAlloc(&host_, count * sizeof(T), cudaHostAllocMapped));
    try {
      PBVR_CUDA_CHECK(cudaHostGetDevicePointer(&device_, host_, 0));
    } catch (...) {
      cudaFreeHost(host_);  // no destructor runs for a constructor that throws
      throw;
    }
  }
  MappedHostArray(const MappedHostArray&) = delete;
  MappedHostArray& operator=(const MappedHostArray&) = delete;
  MappedHostArray(MappedHostArray&& other) noexcept
      : host_(std::exchange(other.host_, nullptr)),
        device_(std::exchange(other.device_, nullptr)) {}
  MappedHostArray& operator=(MappedHostArray&& other) noexcept {
    if (this != &other) {
      if (host_ != nullptr) cudaFreeHost(host_);  // a move must not throw
      host_ = std::exchange(other.host_, nullptr);
      device_ = std::exchange(other.device_, nullptr);
    }
    return *this;
  }
  ~MappedHostArray() {
    if (host_ != nullptr) cudaFreeHost(host_);  // a destructor must not throw
  }

  T* host() const { return host_; }
  T* device() const { return device_; }  // host() as the device sees it

 private:
  T* host_ = nullptr;
  T* device_ = nullptr;
};

}  // namespace pbvr::detail
