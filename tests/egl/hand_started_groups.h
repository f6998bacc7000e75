#pragma once
// What the tests that start compositor groups by hand, from sw-display's printed start lines,
// share (display_hand_rejoin_test.cpp, tests/netns): reading the start lines, counting the
// frames written, and polling with a deadline.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace sw::test::display {

// Frames [0, n) whose folders out/fNNNN exist, counted up to `frames`.
inline int framesDone(const std::string& out, int frames) {
  char name[16];
  for (int f = 0;; ++f) {
    std::snprintf(name, sizeof name, "/f%04d", f);
    if (f >= frames || !std::filesystem::exists(out + name)) return f;
  }
}

// Waits (at most `seconds`) until `done` holds, polling every 5 ms; whether it did.
template <typename Done>
bool waitFor(int seconds, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// sw-display's start lines ("  SW_SESSION_TOKEN_FILE=... mpirun ..."), complete ones only: a
// line without its newline is still being written.
inline std::vector<std::string> startLines(const std::string& text) {
  std::vector<std::string> lines;
  for (size_t at = text.find("  SW_SESSION_TOKEN_FILE="); at != std::string::npos;
       at = text.find("  SW_SESSION_TOKEN_FILE=", at + 1)) {
    const size_t end = text.find('\n', at);
    if (end == std::string::npos) break;
    lines.push_back(text.substr(at, end - at));
  }
  return lines;
}

}  // namespace sw::test::display
