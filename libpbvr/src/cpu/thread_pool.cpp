#include "cpu/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace pbvr::detail {
namespace {

// Set on pool threads, and on a caller while it runs its own task: a
// parallelFor made there runs inline.
thread_local bool tInsideTask = false;

// Outlives the pool (it needs no destructor), so that calls from destructors
// that run after the pool's can tell.
std::atomic<bool> gPoolGone{false};

class InsideTask {
 public:
  InsideTask() : previous_(tInsideTask) { tInsideTask = true; }
  ~InsideTask() { tInsideTask = previous_; }
  InsideTask(const InsideTask&) = delete;
  InsideTask& operator=(const InsideTask&) = delete;

 private:
  bool previous_;
};

class ThreadPool {
 public:
  ThreadPool() = default;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  ~ThreadPool() {
    gPoolGone = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& thread : threads_) {
      // exit() called from inside a task on a pool thread runs this
      // destructor there: that thread cannot join itself.
      if (thread.get_id() == std::this_thread::get_id())
        thread.detach();
      else
        thread.join();
    }
  }

  void run(int workers, WorkerTask task, void* context) {
    std::lock_guard<std::mutex> oneCallAtATime(callMutex_);
    int helpers = 0;
    bool everyThread = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stopping_) {
        grow(workers - 1);
        task_ = task;
        context_ = context;
        workers_ = workers;
        nextWorker_ = 1;
        failure_ = nullptr;
        open_ = true;
        ++generation_;
        helpers = std::min(workers - 1, static_cast<int>(threads_.size()));
        everyThread = helpers == static_cast<int>(threads_.size());
      }
    }
    // Waking only as many threads as the job can use keeps the rest asleep
    // when a small job follows a large one.
    if (everyThread) {
      wake_.notify_all();
    } else {
      for (int i = 0; i < helpers; ++i) wake_.notify_one();
    }
    {
      InsideTask inside;
      try {
        task(context, 0);
      } catch (...) {
        record(std::current_exception());
      }
    }
    std::exception_ptr failure;
    {
      // Closing the job before waiting: a thread that wakes after this finds
      // no job, so none can start on `context` once the wait is over.
      std::unique_lock<std::mutex> lock(mutex_);
      open_ = false;
      idle_.wait(lock, [&] { return active_ == 0; });
      failure = std::move(failure_);
      failure_ = nullptr;
    }
    if (failure) std::rethrow_exception(failure);
  }

  int threadCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(threads_.size());
  }

 private:
  // Called with mutex_ held.
  void grow(int wanted) {
    while (static_cast<int>(threads_.size()) < wanted) {
      try {
        threads_.emplace_back([this] { serve(); });
      } catch (const std::system_error&) {
        return;  // the system refused a thread: run with the ones there are
      }
    }
  }

  void record(std::exception_ptr failure) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failure_) failure_ = std::move(failure);  // the first one wins
  }

  void serve() {
    tInsideTask = true;
    std::uint64_t joined = 0;  // the generation of the last job this thread took part in
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] {
        return stopping_ || (open_ && generation_ != joined && nextWorker_ < workers_);
      });
      if (stopping_) return;
      joined = generation_;
      const int worker = nextWorker_++;
      const WorkerTask task = task_;
      void* const context = context_;
      ++active_;
      lock.unlock();
      try {
        task(context, worker);
      } catch (...) {
        record(std::current_exception());
      }
      lock.lock();
      if (--active_ == 0 && !open_) idle_.notify_one();
    }
  }

  std::mutex callMutex_;  // held by a caller for its whole call
  std::mutex mutex_;      // guards everything below
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::vector<std::thread> threads_;
  bool stopping_ = false;
  // The job in progress: open_ while its caller runs its own task.
  WorkerTask task_ = nullptr;
  void* context_ = nullptr;
  int workers_ = 0;
  int nextWorker_ = 1;
  int active_ = 0;
  bool open_ = false;
  std::uint64_t generation_ = 0;
  std::exception_ptr failure_;
};

ThreadPool& pool() {
  static ThreadPool instance;
  return instance;
}

}  // namespace

void runOnWorkers(int workers, WorkerTask task, void* context) {
  if (workers <= 1 || tInsideTask || gPoolGone) {
    task(context, 0);
    return;
  }
  pool().run(workers, task, context);
}

int poolThreadCount() {
  return gPoolGone ? 0 : pool().threadCount();
}

}  // namespace pbvr::detail
