// pbvr: transparent huge pages for large host arrays.
//
// The first write to fresh memory costs one page fault per 4 KiB page: about
// 14 us each on the 2-core development VM, so the 32 MiB subpixel buffer of a
// 512x512 frame at l = 4 took 60 ms to clear in the first frame, and the
// progressive renderer's 12 MiB of sums 40 ms. Advised for transparent huge
// pages, Linux takes one fault per 2 MiB instead, and mapping a whole range
// in with one call halves the cost of the small pages that remain.
#pragma once

#include <cstddef>
#include <vector>

namespace pbvr::detail {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// Advises the whole 2 MiB pages inside [memory, memory + bytes) for
/// transparent huge pages where the system has them (Linux); elsewhere, or
/// where they are switched off, it does nothing. Call before the first write.
void adviseHugePages(void* memory, std::size_t bytes);

/// Maps in every page of [memory, memory + bytes) with one system call
/// instead of a fault per page (Linux 5.14 and later; elsewhere it does
/// nothing): for memory that is about to be written in full.
void prefaultPages(void* memory, std::size_t bytes);

/// v.resize(count) for an array that is rewritten every frame: storage that
/// has to grow is fresh, advised and mapped in before it is first written (a
/// vector's storage is not 2 MiB aligned: up to 2 MiB at each end stays in
/// small pages); the old contents are not kept then.
template <typename T>
void resizeRewritten(std::vector<T>& v, std::size_t count) {
  if (count > v.capacity()) {
    std::vector<T> fresh;
    fresh.reserve(count);
    adviseHugePages(fresh.data(), count * sizeof(T));
    prefaultPages(fresh.data(), count * sizeof(T));
    v.swap(fresh);
  }
  v.resize(count);
}

}  // namespace pbvr::detail
