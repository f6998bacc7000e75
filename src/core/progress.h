#pragma once
// Progress of a long read on a terminal: "loading brain.nii.gz: 42%" rewritten in place on
// stderr. Silent when stderr is not a terminal (logs, CI) or the job is small, so that
// output files and test logs never fill with carriage returns.

#include <cstdint>
#include <cstdio>
#include <string>

namespace sw {

// Whether `stream` is a terminal: the one test every progress line in shearwall passes before
// it prints (a pipe, a file or a CI log never gets one).
bool isTerminal(std::FILE* stream);

class Progress {
 public:
  // Reports only if total >= minBytes and isTerminal(stream) (or force is set: tests that
  // check the text itself).
  Progress(std::string label, uint64_t total, std::FILE* stream = stderr,
           uint64_t minBytes = uint64_t{16} << 20, bool force = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // done is cumulative; prints only when the whole percentage changes.
  void update(uint64_t done);
  void finish();

 private:
  std::string mLabel;
  uint64_t mTotal;
  std::FILE* mStream;
  bool mActive;
  int mLastPercent = -1;
};

}  // namespace sw
