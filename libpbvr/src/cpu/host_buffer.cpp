#include "cpu/host_buffer.hpp"

#include <cstdlib>
#include <string>

#include "huge_pages.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {

void* allocateHostBytes(std::uint64_t bytes, const char* what) {
  // From 1 MiB on, whole huge pages (huge_pages.hpp): at most twice the size.
  const std::uint64_t alignment = bytes >= kHugePageBytes / 2 ? kHugePageBytes : 64;
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::uint64_t rounded = (bytes + alignment - 1) / alignment * alignment;
  void* memory = rounded > 0 ? std::aligned_alloc(alignment, rounded) : nullptr;
  if (memory == nullptr && rounded > 0)
    throw OutOfMemoryError(std::string(what) + " needs " + std::to_string(bytes >> 20) +
                           " MiB of host memory, which could not be allocated");
  if (alignment == kHugePageBytes) adviseHugePages(memory, rounded);
  return memory;
}

void freeHostBytes(void* memory) {
  std::free(memory);
}

}  // namespace pbvr::detail
