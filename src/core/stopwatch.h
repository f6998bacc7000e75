#pragma once
// Wall-clock milliseconds for stage timings (steady clock: never jumps with the date).

#include <chrono>

namespace sw {

class Stopwatch {
 public:
  Stopwatch() : mStart(std::chrono::steady_clock::now()) {}
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - mStart)
        .count();
  }
  void restart() { mStart = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point mStart;
};

}  // namespace sw
