#pragma once
// ChildProcess: a helper program (Xvfb, the python VTK peer) started by a benchmark or a test,
// with its stdin and stdout as line pipes, its stderr into a log file, and every wait bounded
// by a timeout, so that a peer that hangs or dies costs sw-bench a skipped column (a test a
// clear failure), never a hung or crashed run. POSIX only (fork/exec, poll).
//
// The child runs in its own process group, and stop() signals that group: whatever the
// child started goes with it, and nothing else is touched. The destructor stops a child that
// is still running (SIGTERM, then SIGKILL after a grace period) and never throws.

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace sw::process {

struct ChildOptions {
  std::vector<std::string> argv;  // argv[0] is the program: a path, or a name on PATH
  std::vector<std::string> env;   // NAME=VALUE entries added to (or replacing) ours
  bool pipeStdin = false;         // else /dev/null
  bool pipeStdout = false;        // else into stderrPath as well
  std::string stderrPath;         // empty: /dev/null
  std::vector<int> inheritFds;    // descriptors the child keeps open (e.g. Xvfb -displayfd)
};

class ChildProcess {
 public:
  // Throws sw::Error when the program cannot be started (not found, not executable, fork
  // failed), naming the program and the reason.
  explicit ChildProcess(const ChildOptions& options);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // One line (without its newline) from the child's stdout; nullopt when none came within
  // timeoutS seconds or the child closed its stdout. `closed` tells which.
  std::optional<std::string> readLine(double timeoutS, bool* closed = nullptr);
  // Writes text to the child's stdin; false when the child has gone or the pipe stayed full
  // for timeoutS seconds.
  bool write(const std::string& text, double timeoutS);
  // Closes the child's stdin (end of input) and waits up to graceS for it to exit, then
  // SIGTERM to its group, then SIGKILL. Returns the exit status, or nullopt if it was
  // killed by a signal. Idempotent.
  std::optional<int> stop(double graceS);
  // True while the child has not exited (reaps it if it has).
  bool running();
  pid_t pid() const { return mPid; }

 private:
  bool waitExit(double timeoutS);

  pid_t mPid = -1;
  int mStdin = -1;
  int mStdout = -1;
  std::string mBuffer;  // stdout bytes read past the last returned line
  bool mExited = false;
  int mStatus = 0;  // waitpid's status once mExited
};

// The absolute path of an executable: `name` itself if it contains a '/', else the first
// match on PATH; nullopt if there is none.
std::optional<std::string> findExecutable(const std::string& name);

// The last non-empty line of a log file (a failed helper's own words), at most 300
// characters; empty when there is none.
std::string lastLogLine(const std::string& path);

}  // namespace sw::process
