// ChildProcess: see child_process.h. Between fork and exec the child calls only
// async-signal-safe functions (the benchmark may have worker threads), so every string the
// child needs is built before fork.

#include "process/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/error.h"

extern char** environ;

namespace sw::process {
namespace {

using Clock = std::chrono::steady_clock;

int remainingMs(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

Clock::time_point deadlineAfter(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, seconds)));
}

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Our environment with `overrides` (NAME=VALUE) replacing or adding entries.
std::vector<std::string> mergedEnvironment(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(overrides.begin(), overrides.end(), [&](const auto& o) {
      return o.compare(0, name.size() + 1, name + "=") == 0;
    });
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), overrides.begin(), overrides.end());
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// In the child after fork: report errno on `errorFd` and leave without running any of the
// parent's atexit handlers or destructors.
[[noreturn]] void childFail(int errorFd) {
  const int error = errno;
  [[maybe_unused]] const ssize_t n = ::write(errorFd, &error, sizeof error);
  ::_exit(127);
}

// The child's process group, or the child alone if its group is not there (it exited).
void signalGroup(pid_t pid, int signal) {
  if (::kill(-pid, signal) != 0) ::kill(pid, signal);
}

}  // namespace

std::optional<std::string> findExecutable(const std::string& name) {
  const auto executable = [](const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
           ::access(path.c_str(), X_OK) == 0;
  };
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return name;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (executable(candidate)) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

std::string lastLogLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  // VTK's logger colours its lines; escape sequences would garble a one-line reason.
  std::string clean;
  for (size_t i = 0; i < last.size(); ++i) {
    if (last[i] == '\x1b') {
      while (i < last.size() && last[i] != 'm') ++i;
      continue;
    }
    clean.push_back(last[i]);
  }
  return clean.size() > 300 ? clean.substr(0, 300) + "..." : clean;
}

ChildProcess::ChildProcess(const ChildOptions& options) {
  if (options.argv.empty()) fail("ChildProcess", "no program given");
  const std::optional<std::string> program = findExecutable(options.argv[0]);
  if (!program) fail(options.argv[0], "not found or not executable");
  // A peer that exits while we write its stdin must give us EPIPE, not kill the benchmark.
  ::signal(SIGPIPE, SIG_IGN);

  std::vector<std::string> argvStrings = options.argv;
  std::vector<std::string> envStrings = mergedEnvironment(options.env);
  std::vector<char*> argvPointers = pointers(argvStrings);
  std::vector<char*> envPointers = pointers(envStrings);
  const std::string stderrPath = options.stderrPath.empty() ? "/dev/null" : options.stderrPath;

  int inPipe[2] = {-1, -1}, outPipe[2] = {-1, -1}, errorPipe[2] = {-1, -1};
  const auto closeAll = [&] {
    for (int* p : {inPipe, outPipe, errorPipe}) {
      closeFd(p[0]);
      closeFd(p[1]);
    }
  };
  if ((options.pipeStdin && ::pipe2(inPipe, O_CLOEXEC) != 0) ||
      (options.pipeStdout && ::pipe2(outPipe, O_CLOEXEC) != 0) ||
      ::pipe2(errorPipe, O_CLOEXEC) != 0) {
    const std::string reason = std::strerror(errno);
    closeAll();
    fail(options.argv[0], "cannot create pipes: " + reason);
  }
  const int logFd = ::open(stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (logFd < 0) {
    const std::string reason = std::strerror(errno);
    closeAll();
    fail(stderrPath, "cannot open the log: " + reason);
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string reason = std::strerror(errno);
    closeAll();
    ::close(logFd);
    fail(options.argv[0], "fork failed: " + reason);
  }
  if (pid == 0) {
    ::setpgid(0, 0);
#ifdef __linux__
    // Goes when the benchmark goes, even if it is killed before stop() runs.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
#endif
    const int in = options.pipeStdin ? inPipe[0] : ::open("/dev/null", O_RDONLY);
    if (in < 0 || ::dup2(in, 0) < 0) childFail(errorPipe[1]);
    if (::dup2(options.pipeStdout ? outPipe[1] : logFd, 1) < 0) childFail(errorPipe[1]);
    if (::dup2(logFd, 2) < 0) childFail(errorPipe[1]);
    for (const int fd : options.inheritFds) {
      if (::fcntl(fd, F_SETFD, 0) != 0) childFail(errorPipe[1]);
    }
    ::execve(program->c_str(), argvPointers.data(), envPointers.data());
    childFail(errorPipe[1]);
  }
  // Also here, so that stop() can signal the group even if the child has not run yet.
  ::setpgid(pid, pid);
  mPid = pid;
  ::close(logFd);
  closeFd(inPipe[0]);
  closeFd(outPipe[1]);
  closeFd(errorPipe[1]);
  mStdin = inPipe[1];
  mStdout = outPipe[0];
  // The error pipe closes on a successful exec (O_CLOEXEC) or carries the child's errno.
  int childErrno = 0;
  ssize_t n = 0;
  do {
    n = ::read(errorPipe[0], &childErrno, sizeof childErrno);
  } while (n < 0 && errno == EINTR);
  closeFd(errorPipe[0]);
  if (n > 0) {
    stop(0.0);
    fail(*program, std::string("cannot start: ") + std::strerror(childErrno));
  }
}

ChildProcess::~ChildProcess() { stop(2.0); }

std::optional<std::string> ChildProcess::readLine(double timeoutS, bool* closed) {
  if (closed != nullptr) *closed = false;
  const Clock::time_point deadline = deadlineAfter(timeoutS);
  for (;;) {
    const size_t newline = mBuffer.find('\n');
    if (newline != std::string::npos) {
      std::string line = mBuffer.substr(0, newline);
      mBuffer.erase(0, newline + 1);
      return line;
    }
    if (mStdout < 0) {
      if (closed != nullptr) *closed = true;
      return std::nullopt;
    }
    pollfd p{mStdout, POLLIN, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    char chunk[4096];
    const ssize_t n = ::read(mStdout, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      closeFd(mStdout);
      continue;
    }
    mBuffer.append(chunk, static_cast<size_t>(n));
  }
}

bool ChildProcess::write(const std::string& text, double timeoutS) {
  if (mStdin < 0) return false;
  const Clock::time_point deadline = deadlineAfter(timeoutS);
  size_t done = 0;
  while (done < text.size()) {
    pollfd p{mStdin, POLLOUT, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0 || (p.revents & (POLLERR | POLLHUP)) != 0) return false;
    const ssize_t n = ::write(mStdin, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

bool ChildProcess::running() {
  if (mPid < 0 || mExited) return false;
  int status = 0;
  const pid_t r = ::waitpid(mPid, &status, WNOHANG);
  if (r == mPid || (r < 0 && errno == ECHILD)) {
    mExited = true;
    mStatus = status;
    return false;
  }
  return true;
}

bool ChildProcess::waitExit(double timeoutS) {
  const Clock::time_point deadline = deadlineAfter(timeoutS);
  while (running()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::optional<int> ChildProcess::stop(double graceS) {
  closeFd(mStdin);
  if (mPid >= 0 && !waitExit(graceS)) {
    signalGroup(mPid, SIGTERM);
    if (!waitExit(2.0)) {
      signalGroup(mPid, SIGKILL);
      waitExit(5.0);
    }
  }
  closeFd(mStdout);
  if (mPid < 0 || !mExited || !WIFEXITED(mStatus)) return std::nullopt;
  return WEXITSTATUS(mStatus);
}

}  // namespace sw::process
