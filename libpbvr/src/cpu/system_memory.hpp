// pbvr: how much memory the host has.
//
// Checked before large host allocations: with overcommit, an allocation far
// beyond physical memory can succeed and the process be killed when the
// memory is first touched, instead of getting std::bad_alloc.
#pragma once

#include <unistd.h>

#include <cstdint>

namespace pbvr::detail {

/// Installed memory in bytes, 0 where the system does not say.
inline std::uint64_t physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && pageSize > 0 ? static_cast<std::uint64_t>(pages) * pageSize : 0;
}

}  // namespace pbvr::detail
