#include "net/local_launch.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.h"

namespace sw::net {

std::string compositorProgram() {
  if (const char* path = std::getenv("SW_COMPOSITOR")) return path;
  char self[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    std::string dir(self, static_cast<size_t>(n));
    dir = dir.substr(0, dir.rfind('/'));  // tools/<tool>
    const std::string sibling = dir.substr(0, dir.rfind('/')) + "/sw-compositor/sw-compositor";
    if (::access(sibling.c_str(), X_OK) == 0) return sibling;
  }
  return "sw-compositor";
}

namespace {

// The job's log, opened here rather than in the child so that a log that cannot be made is an
// error and not a silently lost output: created 0600 or truncated, never through a symlink
// (O_NOFOLLOW) and only if it is a regular file (O_NONBLOCK: a FIFO does not hold us up).
int openLog(const std::string& path) {
  const int fd =
      ::open(path.c_str(),
             O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY, 0600);
  if (fd < 0 && errno == ELOOP)
    fail(path, "the compositors' log is a symlink; refusing to follow it");
  if (fd < 0) fail(path, std::string("cannot write the compositors' log: ") + std::strerror(errno));
  struct stat s {};
  if (::fstat(fd, &s) != 0 || !S_ISREG(s.st_mode)) {
    ::close(fd);
    fail(path, "the compositors' log is not a regular file; refusing it");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

}  // namespace

MpiJob::MpiJob(const std::vector<std::string>& mpirunArgs, const std::string& program,
               const std::vector<std::string>& programArgs, const std::string& token,
               const std::string& logPath)
    : mLogPath(logPath) {
  std::vector<std::string> args{"mpirun", "--oversubscribe"};
  args.insert(args.end(), mpirunArgs.begin(), mpirunArgs.end());
  args.push_back(program);
  args.insert(args.end(), programArgs.begin(), programArgs.end());
  const int log = openLog(logPath);
  // Open MPI's session directory, private to this job: mpiruns started together (the pipes of
  // one sw-display, or parallel tests) otherwise share /tmp/ompi.HOST.UID, and one of them
  // can fail with "mkdir ... File exists" while another creates or removes it (seen in CI with
  // the eight groups of a 2x2 stereo wall). Made before the fork, removed once the job ends.
  std::string sessionTemplate = sessionDirTemplate();
  if (::mkdtemp(sessionTemplate.data()) == nullptr) {
    const int error = errno;
    ::close(log);
    fail(sessionTemplate,
         std::string("cannot make mpirun's session folder: ") + std::strerror(error));
  }
  mSessionDir = sessionTemplate;
  mPid = ::fork();
  if (mPid == 0) {
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::setpgid(0, 0);  // its own process group: the destructor kills the whole job
    ::setenv("SW_SESSION_TOKEN", token.c_str(), 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMPI_MCA_orte_tmpdir_base", mSessionDir.c_str(), 1);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp("mpirun", argv.data());
    std::fprintf(stderr, "cannot start mpirun: %s (apt-get install openmpi-bin)\n",
                 std::strerror(errno));
    ::_exit(127);
  }
  const int forkError = errno;
  ::close(log);
  if (mPid < 0) {
    removeSessionDir();
    fail("mpirun", std::string("fork: ") + std::strerror(forkError));
  }
}

std::string MpiJob::sessionDirTemplate() {
  const char* tmp = std::getenv("TMPDIR");
  const std::string base = tmp != nullptr && tmp[0] == '/' ? tmp : "/tmp";
  return base + "/sw-mpirun-XXXXXX";
}

void MpiJob::removeSessionDir() {
  if (mSessionDir.empty()) return;
  std::error_code ignored;  // what Open MPI left; symlinks are removed, never followed
  std::filesystem::remove_all(mSessionDir, ignored);
  mSessionDir.clear();
}

void MpiJob::kill() {
  if (mPid <= 0 || mStatus) return;
  // SIGTERM first: mpirun then ends its ranks (Open MPI puts each rank in its own process
  // group, so only mpirun reaches them); SIGKILL if it has not gone within 3 s.
  ::kill(-mPid, SIGTERM);
  if (wait(3000)) return;
  ::kill(-mPid, SIGKILL);
  int status = 0;
  ::waitpid(mPid, &status, 0);
  mStatus = 128 + SIGKILL;
}

MpiJob::~MpiJob() {
  kill();
  removeSessionDir();
}

std::optional<int> MpiJob::wait(int timeoutMs) {
  if (mStatus) return mStatus;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  for (;;) {
    int status = 0;
    const pid_t done = ::waitpid(mPid, &status, WNOHANG);
    if (done == mPid) {
      mStatus = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return mStatus;
    }
    if (std::chrono::steady_clock::now() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<pid_t> MpiJob::rankPid(int rank) const {
  // Open MPI puts each process's world rank in its environment.
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  DIR* proc = ::opendir("/proc");
  if (!proc) return std::nullopt;
  std::optional<pid_t> found;
  while (dirent* entry = ::readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(entry->d_name));
    if (pid <= 0) continue;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t parent = 0;
    rest >> state >> parent;
    if (parent != mPid || line.find("(sw-compositor)") == std::string::npos) continue;
    std::ifstream environ("/proc/" + std::to_string(pid) + "/environ");
    std::string variable;
    while (std::getline(environ, variable, '\0'))
      if (variable == wanted) found = pid;
  }
  ::closedir(proc);
  return found;
}

std::string MpiJob::log() const {
  std::ifstream in(mLogPath);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sw::net
