// The CPU backend's launcher on its persistent pool: every index once, worker
// numbers exclusive and in range, exceptions out and the pool still usable,
// nested and concurrent calls, and threads reused across calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cpu/parallel_for.hpp"
#include "cpu/thread_pool.hpp"

namespace {

using pbvr::detail::parallelFor;
using pbvr::detail::parallelForWorkers;
using pbvr::detail::workerCount;

// More threads than cores too: the contract does not depend on the machine.
int maxThreads() {
  return std::max(2 * pbvr::detail::resolveThreadCount(0), 6);
}

// Runs parallelForWorkers and checks every index is visited exactly once,
// every worker number is in range and no two chunks hold one at a time.
void expectCoverageAndExclusiveWorkers(int threads, std::int64_t n, std::int64_t grain) {
  std::vector<std::atomic<int>> visits(static_cast<std::size_t>(n));
  const int workers = workerCount(threads, n, grain);
  std::vector<std::atomic<int>> busy(static_cast<std::size_t>(std::max(workers, 1)));
  std::atomic<int> outOfRange{0}, overlaps{0};
  parallelForWorkers(threads, n, grain, [&](int worker, std::int64_t begin, std::int64_t end) {
    if (worker < 0 || worker >= workers) {
      ++outOfRange;
      return;
    }
    if (busy[worker]++ != 0) ++overlaps;
    for (std::int64_t i = begin; i < end; ++i) ++visits[static_cast<std::size_t>(i)];
    std::this_thread::yield();  // give another thread the chance to collide
    --busy[worker];
  });
  EXPECT_EQ(outOfRange, 0) << threads << " threads";
  EXPECT_EQ(overlaps, 0) << threads << " threads";
  for (std::int64_t i = 0; i < n; ++i) {
    ASSERT_EQ(visits[static_cast<std::size_t>(i)], 1)
        << "index " << i << ", " << threads << " threads, n " << n << ", grain " << grain;
  }
}

TEST(ThreadPool, EveryIndexOnceWithExclusiveWorkersForEveryThreadCount) {
  for (int threads = 1; threads <= maxThreads(); ++threads) {
    expectCoverageAndExclusiveWorkers(threads, 10007, 13);
    expectCoverageAndExclusiveWorkers(threads, 5, 1);  // fewer chunks than threads
    expectCoverageAndExclusiveWorkers(threads, 1, 64);
  }
  expectCoverageAndExclusiveWorkers(0, 4096, 7);  // 0 = every core
}

TEST(ThreadPool, EmptyRangesCallNothing) {
  std::atomic<int> calls{0};
  parallelFor(4, 0, 16, [&](std::int64_t, std::int64_t) { ++calls; });
  parallelFor(4, -3, 16, [&](std::int64_t, std::int64_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ThreadPool, TheFirstExceptionPropagatesAndThePoolStaysUsable) {
  for (int round = 0; round < 20; ++round) {
    std::atomic<int> thrown{0};
    try {
      parallelFor(4, 1000, 1, [&](std::int64_t begin, std::int64_t) {
        if (begin % 7 == 3) {
          ++thrown;
          throw std::runtime_error("chunk " + std::to_string(begin));
        }
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& error) {
      EXPECT_EQ(std::string(error.what()).rfind("chunk ", 0), 0u) << error.what();
    }
    // Chunks stop being handed out after a failure; those already running
    // may throw too, at most one per worker.
    EXPECT_GE(thrown, 1);
    EXPECT_LE(thrown, 4);
    expectCoverageAndExclusiveWorkers(4, 1000, 3);
  }
}

TEST(ThreadPool, NestedCallsRunInlineWithoutDeadlock) {
  const std::int64_t outer = 64, inner = 100;
  std::vector<std::atomic<int>> visits(static_cast<std::size_t>(outer * inner));
  std::atomic<int> innerWorkerNotZero{0};
  parallelFor(4, outer, 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t o = begin; o < end; ++o) {
      parallelForWorkers(4, inner, 7, [&](int worker, std::int64_t b, std::int64_t e) {
        if (worker != 0) ++innerWorkerNotZero;
        for (std::int64_t i = b; i < e; ++i) ++visits[static_cast<std::size_t>(o * inner + i)];
      });
    }
  });
  EXPECT_EQ(innerWorkerNotZero, 0);
  for (const std::atomic<int>& v : visits) ASSERT_EQ(v, 1);
}

TEST(ThreadPool, SeveralHostThreadsMayCallAtOnce) {
  std::atomic<int> failures{0};
  std::vector<std::thread> callers;
  for (int caller = 0; caller < 4; ++caller) {
    callers.emplace_back([&, caller] {
      for (int round = 0; round < 50; ++round) {
        const std::int64_t n = 1000 + 37 * caller + round;
        std::vector<std::atomic<int>> visits(static_cast<std::size_t>(n));
        parallelFor(2 + caller, n, 5, [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) ++visits[static_cast<std::size_t>(i)];
        });
        for (const std::atomic<int>& v : visits)
          if (v != 1) ++failures;
      }
    });
  }
  for (std::thread& thread : callers) thread.join();
  EXPECT_EQ(failures, 0);
}

TEST(ThreadPool, ThreadsAreReusedAcrossCalls) {
  const int threads = 4;
  parallelFor(threads, 64, 1, [](std::int64_t, std::int64_t) {});
  const int poolThreads = pbvr::detail::poolThreadCount();
  EXPECT_GE(poolThreads, threads - 1);
  std::mutex mutex;
  std::set<std::thread::id> ids;
  for (int call = 0; call < 200; ++call) {
    parallelFor(threads, 64, 1, [&](std::int64_t, std::int64_t) {
      std::lock_guard<std::mutex> lock(mutex);
      ids.insert(std::this_thread::get_id());
    });
  }
  // The caller and the pool's threads, whatever the number of calls.
  EXPECT_LE(static_cast<int>(ids.size()), poolThreads + 1);
  EXPECT_EQ(pbvr::detail::poolThreadCount(), poolThreads);  // no call of 4 grew it
}

}  // namespace
