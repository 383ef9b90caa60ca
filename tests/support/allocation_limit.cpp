#include "support/allocation_limit.hpp"

#include <cstdlib>
#include <limits>
#include <new>

namespace {

// Constant-initialized and trivial: safe to read from operator new at any
// point of a thread's life.
thread_local std::size_t allocationLimit = std::numeric_limits<std::size_t>::max();

void* allocate(std::size_t bytes) {
  if (bytes > allocationLimit) throw std::bad_alloc();
  if (void* memory = std::malloc(bytes == 0 ? 1 : bytes)) return memory;
  throw std::bad_alloc();
}

}  // namespace

namespace pbvr::test {

AllocationLimit::AllocationLimit(std::size_t maxBytes) {
  allocationLimit = maxBytes;
}

AllocationLimit::~AllocationLimit() {
  allocationLimit = std::numeric_limits<std::size_t>::max();
}

}  // namespace pbvr::test

void* operator new(std::size_t bytes) {
  return allocate(bytes);
}
void* operator new[](std::size_t bytes) {
  return allocate(bytes);
}
void operator delete(void* memory) noexcept {
  std::free(memory);
}
void operator delete[](void* memory) noexcept {
  std::free(memory);
}
void operator delete(void* memory, std::size_t) noexcept {
  std::free(memory);
}
void operator delete[](void* memory, std::size_t) noexcept {
  std::free(memory);
}
