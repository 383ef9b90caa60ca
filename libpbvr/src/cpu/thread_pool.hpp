// pbvr: the CPU backend's persistent worker threads.
//
// Why a pool of our own: the core library depends on nothing but the C++
// standard library, and it runs inside solvers that may run their own OpenMP
// or TBB. Borrowing their runtime would tie pbvr to it (and to its thread
// settings); spawning std::threads on every parallel loop, as pbvr did, costs
// a thread start per worker several times a frame. These threads start once
// and sleep on a condition variable between calls: they never spin, so an
// idle renderer takes no cycles from the solver's cores.
//
// One pool per process, started on first use. Every user of parallelFor (the
// CPU backend, the reference renderer, the CUDA backend's host copy) shares
// it: a backend instance per renderer, each with its own threads, would put
// several cores' worth of threads on each core when a process holds several
// renderers (a GUI's and an in-situ one). The pool grows to the largest
// thread count asked for (RenderSettings::threads varies per call; 0 = every
// core) and keeps its threads until the process exits.
//
// Thread safety: calls from several host threads at once are serialised: a
// call waits until the one before it has finished, then has every thread. A
// call made from inside a task (a nested parallelFor, on the calling thread
// or a pool thread) runs inline on that thread as worker 0, so it cannot
// deadlock waiting for the pool it runs on.
//
// Shutdown: at exit the pool's destructor wakes and joins its threads; a call
// made during or after that (from another static's destructor) runs inline.
#pragma once

namespace pbvr::detail {

/// A task run by several threads at once; `worker` tells them apart.
using WorkerTask = void (*)(void* context, int worker);

/// Calls task(context, worker) once on the calling thread with worker 0 and
/// at the same time on up to workers - 1 pool threads with distinct workers in
/// [1, workers). A worker number may go unused (its thread was late, or could
/// not be started), so the task must finish the whole job from any set of
/// workers that includes 0: pulling work from a shared counter does. Returns
/// once every started task has returned. If tasks throw, the first exception
/// is rethrown here after all of them returned (the others are not stopped:
/// the task should stop pulling work itself); the pool stays usable.
void runOnWorkers(int workers, WorkerTask task, void* context);

/// runOnWorkers for a callable `task(int worker)`.
template <typename Task>
void runOnWorkers(int workers, Task& task) {
  runOnWorkers(
      workers, [](void* context, int worker) { (*static_cast<Task*>(context))(worker); }, &task);
}

/// The threads the pool holds besides its callers' (for tests: it never
/// shrinks and grows only to what was asked).
int poolThreadCount();

}  // namespace pbvr::detail
