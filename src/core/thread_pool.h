#pragma once
// A persistent pool of worker threads for per-frame parallel loops. Threads are created once
// (when the pool is built or first grown), so a frame loop creates no threads: starting and
// joining std::threads every frame cost 50-100 us per thread here and put a thread start on
// every frame's critical path.
//
// Between runs a worker first spins for kSpinMicroseconds (yielding the core to anything
// else runnable), then sleeps on a condition variable. Waking a sleeping thread took about
// 55 us on this 2-core VM, and a frame has two runs (composite, warp) a few ms apart: two
// wake-ups were 5 % of a two-thread frame. The caller waits for the last task the same way.
// A caller that knows a run is coming after a longer pause (a frame loop between frames)
// calls wake() first, so the workers' wake-up overlaps its own serial work (planning the
// view, building tables) instead of delaying the run's first tasks.
//
// run(tasks, fn) calls fn(task, worker) for every task in [0, tasks), spread over the
// calling thread (worker 0) and the pool's threads (workers 1 .. threads - 1), and returns
// when all are done. Worker w owns the w-th contiguous share of the tasks and takes its own
// in increasing order; a worker whose share is done takes the last task left of the share
// with the most left. A frame's row blocks therefore land on the same thread frame after
// frame (while the load stays balanced), so the rows it writes (intermediate and screen) are
// still in that core's cache; with one shared counter they moved between the cores each
// frame.
// fn must not throw (the per-frame path does not throw, docs/architecture.md, "Errors"); the pool
// is not re-entrant: fn must not call run() on the same pool.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sw {

class ThreadPool {
 public:
  // threads: total workers including the caller; 0 means one per hardware thread.
  explicit ThreadPool(int threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(mWorkers.size()) + 1; }
  // Grows or shrinks the pool to `threads` workers (0: hardware threads). Not during run().
  void resize(int threads);

  void run(size_t tasks, const std::function<void(size_t task, int worker)>& fn);

  // Wakes sleeping workers so that they spin (kSpinMicroseconds) waiting for the next run;
  // does nothing to workers already spinning or busy, and runs no task.
  void wake();
  // How many times a worker left its sleep for a wake() rather than for a run (statistics and
  // tests).
  uint64_t wokenAhead() const { return mWokenAhead.load(std::memory_order_relaxed); }

  // Hardware threads, at least 1.
  static int hardwareThreads();

 private:
  // How long an idle worker (or the caller waiting for the last task) polls before it
  // sleeps: longer than the gap between a frame's runs, short enough that an idle display
  // does not keep a core busy.
  static constexpr int kSpinMicroseconds = 2000;

  void workerLoop(int worker);
  // Polls until `done` holds or kSpinMicroseconds pass; true if it held.
  template <typename Done>
  static bool spinUntil(const Done& done);
  void drain(std::unique_lock<std::mutex>& lock, int worker);
  void stopWorkers();

  // Tasks [next, end) of a worker's share not yet handed out.
  struct Share {
    size_t next = 0, end = 0;
  };
  size_t takeTask(size_t worker);

  std::vector<std::thread> mWorkers;
  std::mutex mMutex;
  std::condition_variable mWake, mDone;
  const std::function<void(size_t, int)>* mFn = nullptr;
  size_t mTasks = 0;
  std::vector<Share> mShares;  // one per worker (under mMutex)
  // Written under mMutex; atomic so that spinning threads can poll them without it.
  std::atomic<int> mBusy = 0;             // workers inside the current run's task loop
  std::atomic<uint64_t> mGeneration = 0;  // bumped for every run(), so each worker joins once
  std::atomic<uint64_t> mWakeups = 0;     // bumped for every wake() (under mMutex)
  std::atomic<uint64_t> mWokenAhead = 0;
  std::atomic<bool> mStop = false;
};

}  // namespace sw
