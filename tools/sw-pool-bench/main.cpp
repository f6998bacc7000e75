// sw-pool-bench: what a run() of the frame loop's thread pool (src/core/thread_pool.h) costs
// beyond its tasks. A frame hands the pool two runs (composite, warp) after the caller has
// done serial work, so the workers have gone idle; the figure that matters is how long a run
// of two fixed-length busy tasks takes after such a pause, against the task length. A
// benchmark, not a test: it prints times and checks none.
//
// With --wake-us W the caller calls the pool's wake() W us before the end of its work, as a
// frame does before planning its view.
//
//   sw-pool-bench [--runs N] [--task-us T] [--pause-us P] [--wake-us W] [--threads K]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "core/thread_pool.h"

namespace {

using Clock = std::chrono::steady_clock;

void busyFor(int microseconds) {
  const Clock::time_point end = Clock::now() + std::chrono::microseconds(microseconds);
  while (Clock::now() < end) {
  }
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 400, taskUs = 200, pauseUs = 1000, wakeUs = -1, threads = 2;
  CLI::App app{"sw-pool-bench: the thread pool's cost per run after the caller's serial work"};
  app.add_option("--runs", runs, "runs to time")->check(CLI::Range(1, 1000000));
  app.add_option("--task-us", taskUs, "length of each busy task")->check(CLI::Range(1, 100000));
  app.add_option("--pause-us", pauseUs, "caller's serial work before each run")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--wake-us", wakeUs, "call wake() this long before the caller's work ends")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--threads", threads, "pool size, caller included")->check(CLI::Range(2, 256));
  CLI11_PARSE(app, argc, argv);

  sw::ThreadPool pool(threads);
  std::vector<double> us;
  us.reserve(static_cast<size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    if (wakeUs >= 0 && wakeUs < pauseUs) {
      busyFor(pauseUs - wakeUs);
      pool.wake();
      busyFor(wakeUs);
    } else {
      if (wakeUs >= 0) pool.wake();
      busyFor(pauseUs);
    }
    const Clock::time_point start = Clock::now();
    pool.run(static_cast<size_t>(threads), [&](size_t, int) { busyFor(taskUs); });
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  std::sort(us.begin(), us.end());
  const double median = us[us.size() / 2];
  std::printf(
      "sw-pool-bench: %d threads, %d runs of %d x %d us tasks, each after %d us of caller work "
      "(wake() %d us before its end; -1: none)\n"
      "  run median %.1f us, 90th percentile %.1f us: %.1f us beyond the task\n",
      threads, runs, threads, taskUs, pauseUs, wakeUs, median, us[us.size() * 9 / 10],
      median - static_cast<double>(taskUs));
  return 0;
}
