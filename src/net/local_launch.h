#pragma once
// Starts `mpirun ... sw-compositor` on this machine, as the display side does for a local
// run (sw-display --launch local, the benchmarks, the MPI tests), and watches it: its output
// goes to a log file (opened before mpirun starts: created 0600 or truncated, never through a
// symlink, only a regular file), waits have timeouts, and the job is killed when the object goes
// away, so nothing leaves compositors behind or hangs. The session token travels in the job's
// environment (SW_SESSION_TOKEN), never on its command line. Root is allowed through Open
// MPI's environment variables (harmless for other users), and --oversubscribe lets a
// 2-core machine run 4 ranks.

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace sw::net {

// The sw-compositor to start: $SW_COMPOSITOR if set, else the one built beside the running
// program (build/<preset>/tools/<tool>/ -> tools/sw-compositor/sw-compositor), else
// "sw-compositor" from PATH.
std::string compositorProgram();

class MpiJob {
 public:
  // mpirunArgs: what goes between `mpirun --oversubscribe` and the program (e.g. {"-np",
  // "3"}); programArgs: sw-compositor's own. Throws sw::Error naming the log when it is a
  // symlink, not a regular file or cannot be written, and when mpirun cannot be started. A log
  // in a shared folder belongs in a net::PrivateDir (net/session_token.h).
  MpiJob(const std::vector<std::string>& mpirunArgs, const std::string& program,
         const std::vector<std::string>& programArgs, const std::string& token,
         const std::string& logPath);
  ~MpiJob();
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  // The job's exit status once it ended within timeoutMs, or nothing.
  std::optional<int> wait(int timeoutMs);
  // Ends the job now (SIGTERM to mpirun's process group, SIGKILL after 3 s) and reaps it.
  void kill();
  // The PID of the sw-compositor process of world rank `rank` (mpirun's children).
  std::optional<pid_t> rankPid(int rank) const;
  std::string log() const;

 private:
  static std::string sessionDirTemplate();
  void removeSessionDir();

  pid_t mPid = -1;
  std::optional<int> mStatus;
  std::string mLogPath;
  std::string mSessionDir;  // Open MPI's session folder for this job (OMPI_MCA_orte_tmpdir_base)
};

}  // namespace sw::net
