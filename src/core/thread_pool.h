#pragma once
// A persistent pool of worker threads for per-frame parallel loops. Threads are created once
// (when the pool is built or first grown) and sleep on a condition variable between frames,
// so a frame loop creates no threads: starting and joining std::threads every frame cost
// 50-100 us per thread here and put a thread start on every frame's critical path.
//
// run(tasks, fn) calls fn(task, worker) for every task in [0, tasks), spread over the
// calling thread (worker 0) and the pool's threads (workers 1 .. threads - 1); tasks are
// taken in increasing order from a shared counter, and run() returns when all are done.
// fn must not throw (the per-frame path does not throw, docs/architecture.md, "Errors"); the pool
// is not re-entrant: fn must not call run() on the same pool.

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

  // Hardware threads, at least 1.
  static int hardwareThreads();

 private:
  void workerLoop(int worker);
  void drain(std::unique_lock<std::mutex>& lock, int worker);
  void stopWorkers();

  std::vector<std::thread> mWorkers;
  std::mutex mMutex;
  std::condition_variable mWake, mDone;
  const std::function<void(size_t, int)>* mFn = nullptr;
  size_t mTasks = 0;
  size_t mNext = 0;          // next task to hand out (under mMutex)
  int mBusy = 0;             // workers inside the current run's task loop
  uint64_t mGeneration = 0;  // bumped for every run(), so a sleeping worker joins each once
  bool mStop = false;
};

}  // namespace sw
