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
  mShares.assign(static_cast<size_t>(wanted), Share{});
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
  for (;;) {
    const size_t task = takeTask(static_cast<size_t>(worker));
    if (task == mTasks) return;
    lock.unlock();
    (*mFn)(task, worker);
    lock.lock();
  }
}

// The next task of the worker's own share, else the last one of the share with the most
// left (its owner works from the other end), else mTasks. Under mMutex.
size_t ThreadPool::takeTask(size_t worker) {
  Share& own = mShares[worker];
  if (own.next < own.end) return own.next++;
  Share* richest = nullptr;
  for (Share& share : mShares)
    if (share.end > share.next &&
        (richest == nullptr || share.end - share.next > richest->end - richest->next))
      richest = &share;
  if (richest == nullptr) return mTasks;
  return --richest->end;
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
    const size_t workers = mShares.size();
    for (size_t w = 0; w < workers; ++w)
      mShares[w] = {tasks * w / workers, tasks * (w + 1) / workers};
    mBusy = 1;  // the caller
    ++mGeneration;
  }
  mWake.notify_all();
  std::unique_lock lock(mMutex);
  drain(lock, 0);
  --mBusy;
  // Every task has been handed out; wait for the workers still finishing theirs. A worker
  // that wakes after this point finds every share empty and does nothing.
  if (mBusy != 0) {
    lock.unlock();
    spinUntil([this] { return mBusy.load(std::memory_order_acquire) == 0; });
    lock.lock();
  }
  mDone.wait(lock, [this] { return mBusy == 0; });
  mFn = nullptr;
  mTasks = 0;
}

void ThreadPool::wake() {
  if (mWorkers.empty()) return;
  {
    const std::lock_guard lock(mMutex);
    ++mWakeups;
  }
  mWake.notify_all();
}

void ThreadPool::workerLoop(int worker) {
  uint64_t seen = 0, seenWakeups = 0;
  const auto ready = [&] { return mStop || mGeneration != seen || mWakeups != seenWakeups; };
  std::unique_lock lock(mMutex);
  for (;;) {
    if (!ready()) {
      lock.unlock();
      spinUntil(ready);
      lock.lock();
    }
    if (!ready()) {
      mWake.wait(lock, ready);
      if (!mStop && mGeneration == seen) ++mWokenAhead;
    }
    if (mStop) return;
    seenWakeups = mWakeups;
    if (mGeneration == seen) continue;  // a wake() ahead of a run: spin afresh for it
    seen = mGeneration;
    ++mBusy;
    drain(lock, worker);
    if (--mBusy == 0) mDone.notify_all();
  }
}

}  // namespace sw
