#pragma once
// A program a test starts and must be able to end whole: it runs in a session of its own
// (POSIX_SPAWN_SETSID), with stdout and stderr in files, and killSession() sends SIGKILL to
// every process of that session. A session, not a process group, because mpirun puts each
// rank in a process group of its own, while every process it starts stays in its session; so
// killing the session of `mpirun ... sw-compositor` is a crash of the whole compositor group
// (mpirun, its ranks, and on another host the Open MPI daemon's ssh-like agent). The destructor
// kills what is left, so a failed assertion leaves nothing running. Every wait has a deadline.
// Used by the hand-restart test (display_hand_rejoin_test.cpp) and tests/netns.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace sw::test {

class SessionChild {
 public:
  using Clock = std::chrono::steady_clock;

  // argv[0] is a path; `environment` entries NAME=VALUE are added to (or replace) the test's.
  SessionChild(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
               const std::string& stdoutPath, const std::string& stderrPath) {
    std::vector<std::string> env = environment;
    for (char** e = environ; *e; ++e) {
      const std::string entry = *e;
      const std::string name = entry.substr(0, entry.find('='));
      if (std::none_of(environment.begin(), environment.end(),
                       [&](const std::string& x) { return x.rfind(name + "=", 0) == 0; }))
        env.push_back(entry);
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, stdoutPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&actions, 2, stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSID);
    std::vector<std::string> args = argv;
    std::vector<char*> cargs, cenv;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    for (std::string& e : env) cenv.push_back(e.data());
    cenv.push_back(nullptr);
    if (::posix_spawn(&mPid, cargs[0], &actions, &attributes, cargs.data(), cenv.data()) != 0)
      mPid = -1;
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~SessionChild() {
    if (mPid <= 0) return;
    killSession();
  }
  SessionChild(const SessionChild&) = delete;
  SessionChild& operator=(const SessionChild&) = delete;

  pid_t pid() const { return mPid; }

  // The exit status (128 + signal when killed) once it ended before `deadline`, or nothing.
  std::optional<int> waitUntil(Clock::time_point deadline) {
    while (!mStatus && mPid > 0) {
      int status = 0;
      if (::waitpid(mPid, &status, WNOHANG) == mPid)
        mStatus = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      else if (Clock::now() >= deadline)
        break;
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return mStatus;
  }
  bool running() { return !waitUntil(Clock::now()); }

  // The processes of the session now (its leader's pid is the session id).
  std::vector<pid_t> sessionProcesses() const {
    std::vector<pid_t> found;
    for (const std::filesystem::directory_entry& entry :
         std::filesystem::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
      std::ifstream stat(entry.path() / "stat");
      std::string line;
      if (!std::getline(stat, line) || line.rfind(')') == std::string::npos) continue;
      std::istringstream rest(line.substr(line.rfind(')') + 2));
      char state = '?';
      pid_t parent = 0, group = 0, session = 0;
      rest >> state >> parent >> group >> session;
      if (session == mPid && state != 'Z' && state != 'X') found.push_back(std::stoi(name));
    }
    return found;
  }

  // SIGKILL to every process of the session, until none is left (at most 5 s), and reaps the
  // leader. A crash of everything the command started.
  void killSession() {
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    for (std::vector<pid_t> left = sessionProcesses(); !left.empty() && Clock::now() < deadline;
         left = sessionProcesses()) {
      for (pid_t p : left) ::kill(p, SIGKILL);
      waitUntil(Clock::now() + std::chrono::milliseconds(20));
    }
    if (!waitUntil(deadline)) {
      ::kill(mPid, SIGKILL);
      waitUntil(Clock::now() + std::chrono::seconds(5));
    }
  }

 private:
  pid_t mPid = -1;
  std::optional<int> mStatus;
};

}  // namespace sw::test
