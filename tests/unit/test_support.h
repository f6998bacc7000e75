#pragma once
// Small helpers shared by the unit tests: a per-test scratch folder, whole-file I/O and the
// largest channel difference of two images.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"

namespace sw::test {

// A fresh empty folder under the build tree's temporary area, unique per test; removed when
// the object goes away unless the test failed (so its files can be inspected).
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return mPath; }
  std::string file(const std::string& name) const { return mPath + "/" + name; }

 private:
  std::string mPath;
};

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes);
std::vector<uint8_t> readBytes(const std::string& path);
void writeText(const std::string& path, const std::string& text);

// `text` with the first occurrence of `from` replaced by `to`; a test failure if there is none.
std::string replacedFirst(std::string text, const std::string& from, const std::string& to);
// The 1-based line of `text` on which `marker` first occurs; a test failure if it does not.
int lineOf(const std::string& text, const std::string& marker);

// The message of the sw::Error that f throws, or a test failure (and "") if it throws none.
std::string errorOf(const std::function<void()>& f);

// Runs a shell command line, returns its exit status; stdout and stderr are captured.
struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr together
};
CommandResult runCommand(const std::string& commandLine);

// Runs fn in a forked child and hands back what it returned, through a pipe, with how the
// child ended: for code that might hang (an alarm of alarmSeconds, 0 for none, ends it) or
// that measures the child's own resources (peak memory) apart from the test process.
struct ChildResult {
  std::string output;  // fn's return value, as far as the child got to write it
  int waitStatus = 0;  // as waitpid gives it
  bool exited() const;
  bool endedByAlarm() const;
};
ChildResult runInChild(const std::function<std::string()>& fn, unsigned alarmSeconds = 0);

// max over pixels and the four channels of |a - b|; the images must have the same size.
double maxChannelDifference(const Image& a, const Image& b);

}  // namespace sw::test
