#pragma once
// sw-display as a child process for the display tests here: started with its arguments, its
// output read through a pipe with a bound on every wait, killed and reaped if the test ends
// first.

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sw::test {

inline const std::string kDisplay = std::string(SW_TOOLS_DIR) + "/sw-display/sw-display";

// sw-display started with `args`, its stdout on a pipe; killed and reaped if still running when
// the object goes away.
class DisplayProcess {
 public:
  // withStderr: stderr goes to the same pipe as stdout (output() holds both).
  DisplayProcess(const std::vector<std::string>& args, bool withoutXdgRuntimeDir,
                 bool withStderr = false) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    mPid = ::fork();
    if (mPid == 0) {
      ::dup2(fds[1], 1);
      if (withStderr) ::dup2(fds[1], 2);
      ::close(fds[0]);
      ::close(fds[1]);
      if (withoutXdgRuntimeDir) ::unsetenv("XDG_RUNTIME_DIR");
      std::vector<std::string> all{kDisplay};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(kDisplay.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    mOut = fds[0];
  }
  ~DisplayProcess() {
    if (mPid > 0 && !mStatus) {
      ::kill(mPid, SIGKILL);
      ::waitpid(mPid, nullptr, 0);
    }
    if (mOut >= 0) ::close(mOut);
  }
  DisplayProcess(const DisplayProcess&) = delete;
  DisplayProcess& operator=(const DisplayProcess&) = delete;

  pid_t pid() const { return mPid; }
  const std::string& output() const { return mText; }

  // Reads stdout until it holds `needle` and the line it is on is complete; false after
  // `timeoutMs` or at the end of the output.
  bool readUntil(const std::string& needle, int timeoutMs) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    for (;;) {
      const size_t at = mText.find(needle);
      if (at != std::string::npos && mText.find('\n', at) != std::string::npos) return true;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0 || mOut < 0) return false;
      pollfd p{mOut, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(mOut, buffer, sizeof buffer);
      if (n <= 0) return false;
      mText.append(buffer, static_cast<size_t>(n));
    }
  }

  // Reads stdout to its end (the process exited or closed it); false after timeoutMs.
  bool readToEnd(int timeoutMs) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    while (mOut >= 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd p{mOut, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(mOut, buffer, sizeof buffer);
      if (n <= 0) {
        ::close(mOut);
        mOut = -1;
        return true;
      }
      mText.append(buffer, static_cast<size_t>(n));
    }
    return true;
  }

  // The raw wait status once it ended within timeoutMs, or nothing.
  std::optional<int> wait(int timeoutMs) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    while (!mStatus) {
      int status = 0;
      if (::waitpid(mPid, &status, WNOHANG) == mPid) mStatus = status;
      if (mStatus || std::chrono::steady_clock::now() > end) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return mStatus;
  }

 private:
  pid_t mPid = -1;
  int mOut = -1;
  std::string mText;
  std::optional<int> mStatus;
};

// The text between `before` and the next `after` in `text`, or "".
inline std::string between(const std::string& text, const std::string& before,
                           const std::string& after) {
  const size_t start = text.find(before);
  if (start == std::string::npos) return "";
  const size_t from = start + before.size();
  const size_t end = text.find(after, from);
  return end == std::string::npos ? "" : text.substr(from, end - from);
}

}  // namespace sw::test
