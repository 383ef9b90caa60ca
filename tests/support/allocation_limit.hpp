// Test helpers: make host allocations fail without using up the machine.
//
// The test binaries that link allocation_limit.cpp replace the global
// operator new (and new[]) with one that throws std::bad_alloc for a request
// larger than the calling thread's limit, which is unlimited unless an
// AllocationLimit is alive on that thread. Other threads, aligned new and
// malloc (VTK's data arrays) are not limited.
#pragma once

#include <cstddef>

namespace pbvr::test {

/// While alive, operator new on this thread throws std::bad_alloc for any
/// request larger than `maxBytes`. Not nestable.
class AllocationLimit {
 public:
  explicit AllocationLimit(std::size_t maxBytes);
  ~AllocationLimit();
  AllocationLimit(const AllocationLimit&) = delete;
  AllocationLimit& operator=(const AllocationLimit&) = delete;
};

}  // namespace pbvr::test
