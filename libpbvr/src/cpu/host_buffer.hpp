// pbvr: uninitialised host arrays that the CPU backend keeps between frames.
//
// The backend rewrites its large arrays (subpixel keys, tile bins, per-cell
// counts) every frame, so they need no initialisation, and it keeps them so
// that a steady stream of frames does not allocate. Arrays from 1 MiB on are
// made of whole transparent huge pages (huge_pages.hpp), whose first writes
// fault once per 2 MiB instead of once per 4 KiB.
#pragma once

#include <cstdint>
#include <memory>
#include <type_traits>

#include "cpu/system_memory.hpp"

namespace pbvr::detail {

/// Uninitialised memory for `bytes` bytes, 64-byte aligned (whole advised
/// 2 MiB pages from 1 MiB on); throws OutOfMemoryError naming `what` when it
/// cannot be allocated.
void* allocateHostBytes(std::uint64_t bytes, const char* what);
void freeHostBytes(void* memory);

template <typename T>
class HostBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "HostBuffer holds plain values and never constructs them");

 public:
  /// Makes room for `count` values. Growing drops the old contents (every
  /// user rewrites its array each frame); a smaller count keeps the memory.
  void reserve(std::uint64_t count, const char* what) {
    if (count <= capacity_) return;
    data_.reset();
    capacity_ = 0;
    data_.reset(static_cast<T*>(allocateHostBytes(count * sizeof(T), what)));
    capacity_ = count;
  }
  T* data() const { return data_.get(); }
  T& operator[](std::uint64_t index) const { return data_.get()[index]; }

 private:
  struct Free {
    void operator()(T* memory) const { freeHostBytes(memory); }
  };
  std::unique_ptr<T, Free> data_;
  std::uint64_t capacity_ = 0;
};

}  // namespace pbvr::detail
