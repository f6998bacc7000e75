// The persistent thread pool: every task runs exactly once per run, on a worker id in range,
// run after run with the same threads (no thread per frame), and tasks really run at the same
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
