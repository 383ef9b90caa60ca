// pbvr: the CPU backend's launcher.
//
// parallelFor(threads, n, grain, body) calls body(begin, end) over chunks of
// [0, n) on `threads` threads; chunks are handed out dynamically, because cell
// sizes (and so per-cell work) vary by orders of magnitude. Results must not
// depend on which thread runs a chunk: every body here writes either disjoint
// outputs or into per-thread state whose merge does not depend on the order.
// parallelForWorkers passes the thread's number too, for such state.
//
// The threads are the process's persistent pool (thread_pool.hpp, which says
// what happens when several host threads call at once and when a body calls
// parallelFor itself: it runs inline).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>

#include "cpu/thread_pool.hpp"

namespace pbvr::detail {

inline int resolveThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware > 0 ? static_cast<int>(hardware) : 1;
}

/// The number of threads parallelFor(threads, n, grain, ...) uses at most.
inline int workerCount(int threads, std::int64_t n, std::int64_t grain) {
  if (n <= 0) return 0;
  grain = std::max<std::int64_t>(grain, 1);
  return static_cast<int>(std::min<std::int64_t>(std::max(threads, 1), (n + grain - 1) / grain));
}

/// body(worker, begin, end), worker in [0, workerCount(threads, n, grain)):
/// no two chunks with the same worker number run at the same time. If a body
/// throws, no further chunks start and the first exception is rethrown here
/// once every running chunk has returned.
template <typename Body>
void parallelForWorkers(int threads, std::int64_t n, std::int64_t grain, const Body& body) {
  const int workers = workerCount(threads, n, grain);
  if (workers == 0) return;
  grain = std::max<std::int64_t>(grain, 1);
  if (workers == 1) {
    body(0, std::int64_t{0}, n);
    return;
  }
  const std::int64_t chunks = (n + grain - 1) / grain;
  std::atomic<std::int64_t> nextChunk{0};
  auto work = [&](int worker) {
    try {
      for (std::int64_t chunk = nextChunk++; chunk < chunks; chunk = nextChunk++)
        body(worker, chunk * grain, std::min(n, (chunk + 1) * grain));
    } catch (...) {
      nextChunk = chunks;  // the other workers stop after their current chunk
      throw;
    }
  };
  runOnWorkers(workers, work);
}

template <typename Body>
void parallelFor(int threads, std::int64_t n, std::int64_t grain, const Body& body) {
  parallelForWorkers(threads, n, grain,
                     [&](int, std::int64_t begin, std::int64_t end) { body(begin, end); });
}

}  // namespace pbvr::detail
