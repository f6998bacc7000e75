// The persistent thread pool: every task runs exactly once per run, on a worker id in range,
// run after run with the same threads (no thread per frame), each worker starting on its own
// share of the tasks, and tasks really run at the same
// time (two tasks that wait for each other finish only if two workers hold them at once; the
// wait has a timeout, so a serial pool fails instead of hanging).

#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace sw {
namespace {

TEST(ThreadPool, EveryTaskRunsOnceOnAWorkerInRange) {
  for (const int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int round = 0; round < 200; ++round) {
      const size_t tasks = static_cast<size_t>(round % 37);
      std::vector<std::atomic<int>> ran(tasks);
      std::atomic<bool> badWorker{false};
      pool.run(tasks, [&](size_t t, int worker) {
        ran[t]++;
        if (worker < 0 || worker >= threads) badWorker = true;
      });
      for (size_t t = 0; t < tasks; ++t) ASSERT_EQ(ran[t].load(), 1) << threads << " " << t;
      EXPECT_FALSE(badWorker);
    }
  }
}

TEST(ThreadPool, RunsReuseTheSameThreads) {
  ThreadPool pool(3);
  std::mutex mutex;
  std::set<std::thread::id> seen;
  for (int round = 0; round < 100; ++round)
    pool.run(64, [&](size_t, int) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      const std::lock_guard lock(mutex);
      seen.insert(std::this_thread::get_id());
    });
  EXPECT_LE(seen.size(), 3u);  // the caller and the pool's two threads, never new ones
}

TEST(ThreadPool, TasksRunConcurrently) {
  ThreadPool pool(2);
  std::mutex mutex;
  std::condition_variable cv;
  int arrived = 0;
  std::atomic<int> met{0};
  pool.run(2, [&](size_t, int) {
    std::unique_lock lock(mutex);
    ++arrived;
    cv.notify_all();
    if (cv.wait_for(lock, std::chrono::seconds(10), [&] { return arrived == 2; })) ++met;
  });
  EXPECT_EQ(met.load(), 2);
}

// Each worker starts on its own contiguous share (the caller on [0, 32), the pool thread on
// [32, 64)), and a worker with nothing left takes from the end of the fullest share: the
// caller holds task 0 until the pool thread has started a task (10 s timeout), so the pool
// thread's first task shows which rule handed it out (a shared counter gives task 1).
TEST(ThreadPool, WorkersStartOnTheirOwnShareAndStealFromTheEnd) {
  ThreadPool pool(2);
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::vector<size_t>> taken(2);
  pool.run(64, [&](size_t task, int worker) {
    std::unique_lock lock(mutex);
    taken[static_cast<size_t>(worker)].push_back(task);
    cv.notify_all();
    if (task == 0) cv.wait_for(lock, std::chrono::seconds(10), [&] { return !taken[1].empty(); });
  });
  ASSERT_FALSE(taken[1].empty());
  EXPECT_EQ(taken[1].front(), 32u);
  EXPECT_EQ(taken[0].front(), 0u);
  std::set<size_t> all;
  for (const auto& list : taken) all.insert(list.begin(), list.end());
  EXPECT_EQ(all.size(), 64u);
  // Taken from its own share in increasing order, then (if at all) stolen from the end of
  // the other: the stolen tasks come in decreasing order.
  for (const auto& list : taken) {
    size_t own = 1;
    while (own < list.size() && list[own] == list[own - 1] + 1) ++own;
    for (size_t i = own + 1; i < list.size(); ++i) EXPECT_LT(list[i], list[i - 1]);
  }
}

// wake() brings a sleeping worker out of its sleep without a run: after the pool has been idle
// five times longer than a worker spins (so both workers sleep), wake() is counted once per
// worker within 10 s (a wake() that did nothing never is), no task runs, and the next run
// still runs every task once.
TEST(ThreadPool, WakeBringsSleepingWorkersOutAheadOfARun) {
  ThreadPool pool(3);
  std::atomic<int> count{0};
  pool.run(6, [&](size_t, int) { ++count; });
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const uint64_t before = pool.wokenAhead();
  pool.wake();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (pool.wokenAhead() < before + 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  EXPECT_EQ(pool.wokenAhead(), before + 2);
  EXPECT_EQ(count.load(), 6);
  pool.run(6, [&](size_t, int) { ++count; });
  EXPECT_EQ(count.load(), 12);
}

TEST(ThreadPool, ResizeAndZeroMeanHardware) {
  ThreadPool pool(1);
  pool.resize(4);
  EXPECT_EQ(pool.threads(), 4);
  pool.resize(0);
  EXPECT_EQ(pool.threads(), ThreadPool::hardwareThreads());
  std::atomic<int> count{0};
  pool.run(100, [&](size_t, int) { ++count; });
  EXPECT_EQ(count.load(), 100);
  pool.run(0, [&](size_t, int) { ++count; });
  EXPECT_EQ(count.load(), 100);
}

}  // namespace
}  // namespace sw
