// pbvr: a grow-only device allocation owned on the host side. Move-only;
// the destructor never throws (it ignores the status of cudaFree).
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <utility>

#include "cuda/cuda_check.hpp"

namespace pbvr::detail {

template <typename T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), capacity_(std::exchange(other.capacity_, 0)) {}
  DeviceBuffer& operator=(DeviceBuffer&& other) noexcept {
    if (this != &other) {
      if (data_ != nullptr) cudaFree(data_);  // a move must not throw
      data_ = std::exchange(other.data_, nullptr);
      capacity_ = std::exchange(other.capacity_, 0);
    }
    return *this;
  }
  ~DeviceBuffer() {
    if (data_ != nullptr) cudaFree(data_);  // a destructor must not throw
  }

  /// Makes room for `count` elements; the contents are undefined after growth.
  void reserve(std::size_t count) {
    if (count <= capacity_) return;
    if (data_ != nullptr) PBVR_CUDA_CHECK(cudaFree(data_));
    data_ = nullptr;
    capacity_ = 0;
    PBVR_CUDA_CHECK(cudaMalloc(&data_, count * sizeof(T)));
    capacity_ = count;
  }
  /// Bytes that reserve(count) would newly allocate.
  std::size_t growthBytes(std::size_t count) const {
    return count > capacity_ ? count * sizeof(T) : 0;
  }

  std::size_t capacity() const { return capacity_; }
  T* data() { return data_; }
  const T* data() const { return data_; }

 private:
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

}  // namespace pbvr::detail
