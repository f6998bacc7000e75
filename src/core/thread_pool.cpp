#include "core/thread_pool.h"

#include <algorithm>
#include <chrono>

namespace sw {

ThreadPool::ThreadPool(int threads) { resize(threads); }

ThreadPool::~ThreadPool() { stopWorkers(); }

int ThreadPool::hardwareThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void ThreadPool::resize(int threads) {
  const int wanted = std::max(1, threads > 0 ? threads : hardwareThreads());
  if (wanted == this->threads()) return;
  stopWorkers();
  mStop = false;
  for (int w = 1; w < wanted; ++w) mWorkers.emplace_back([this, w] { workerLoop(w); });
}

void ThreadPool::stopWorkers() {
  {
    const std::lock_guard lock(mMutex);
    mStop = true;
  }
  mWake.notify_all();
  for (std::thread& t : mWorkers) t.join();
  mWorkers.clear();
}

// Takes tasks until none are left; `lock` holds mMutex on entry and on return. Tasks are
// handed out under the mutex: a task is a block of rows (tens of microseconds at least), so
// one lock per task costs nothing measurable.
void ThreadPool::drain(std::unique_lock<std::mutex>& lock, int worker) {
  while (mNext < mTasks) {
    const size_t task = mNext++;
    lock.unlock();
    (*mFn)(task, worker);
    lock.lock();
  }
}

template <typename Done>
bool ThreadPool::spinUntil(const Done& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(kSpinMicroseconds);
  for (int i = 0;; ++i) {
    if (done()) return true;
    // Check the clock and offer the core to other runnable threads only every so often.
    if ((i & 63) == 63) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::yield();
    }
  }
}

void ThreadPool::run(size_t tasks, const std::function<void(size_t task, int worker)>& fn) {
  if (tasks == 0) return;
  if (mWorkers.empty()) {
    for (size_t t = 0; t < tasks; ++t) fn(t, 0);
    return;
  }
  {
    const std::lock_guard lock(mMutex);
    mFn = &fn;
    mTasks = tasks;
    mNext = 0;
    mBusy = 1;  // the caller
    ++mGeneration;
  }
  mWake.notify_all();
  std::unique_lock lock(mMutex);
  drain(lock, 0);
  --mBusy;
  // Every task has been handed out; wait for the workers still finishing theirs. A worker
  // that wakes after this point sees mNext == mTasks and does nothing.
  if (mBusy != 0) {
    lock.unlock();
    spinUntil([this] { return mBusy.load(std::memory_order_acquire) == 0; });
    lock.lock();
  }
  mDone.wait(lock, [this] { return mBusy == 0; });
  mFn = nullptr;
  mTasks = 0;
}

void ThreadPool::workerLoop(int worker) {
  uint64_t seen = 0;
  std::unique_lock lock(mMutex);
  for (;;) {
    if (!mStop && mGeneration == seen) {
      lock.unlock();
      spinUntil([&] {
        return mStop.load(std::memory_order_acquire) ||
               mGeneration.load(std::memory_order_acquire) != seen;
      });
      lock.lock();
    }
    mWake.wait(lock, [&] { return mStop || mGeneration != seen; });
    if (mStop) return;
    seen = mGeneration;
    if (mNext >= mTasks) continue;  // this run is already fully handed out
    ++mBusy;
    drain(lock, worker);
    if (--mBusy == 0) mDone.notify_all();
  }
}

}  // namespace sw
