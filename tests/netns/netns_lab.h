#pragma once
// Three hosts on one machine for the multi-host tests (docs/multi-host.md): a lab of
// tools/netns/sw-netns (network namespaces a, b, c; a holds the display at 10.77.0.1 and
// routes between the links to b, 10.77.1.2, and to c, 10.77.2.2), named after the test's PID
// so parallel ctest runs do not clash, removed by the destructor also when an assertion
// failed. Compositor groups are started from sw-display's printed line as a user on host a
// would, with Open MPI told through its environment how to reach the other hosts: the rsh
// agent tools/netns/netns-rsh (enters the namespace holding the host's address), a hostfile
// per group, and the TCP interfaces of the lab's range for both the daemons' channel (oob) and
// the ranks' messages (btl). Every `ip`/`tc` call runs under a timeout (in sw-netns), and every
// process under `timeout` in its own session (tests/egl/session_child.h).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "session_child.h"
#include "test_support.h"

namespace sw::test::netns {

inline std::string sourcePath(const std::string& relative) {
  return std::string(SW_SOURCE_DIR) + "/" + relative;
}
inline std::string toolPath(const std::string& name) {
  return std::string(SW_TOOLS_DIR) + "/" + name + "/" + name;
}

// The address of each host, and the display's.
inline constexpr const char* kDisplayAddress = "10.77.0.1";
inline std::string hostAddress(char host) { return host == 'b' ? "10.77.1.2" : "10.77.2.2"; }

class Lab {
 public:
  Lab() : mName("sw" + std::to_string(::getpid())) {
    const CommandResult up = runCommand("timeout -k 5 60 " + sourcePath("tools/netns/sw-netns") +
                                        " up " + mName + " 2>&1");
    mMade = up.status == 0;
    mWhy = up.output;
  }
  ~Lab() {
    if (mMade)
      runCommand("timeout -k 5 60 " + sourcePath("tools/netns/sw-netns") + " down " + mName +
                 " 2>&1");
  }
  Lab(const Lab&) = delete;
  Lab& operator=(const Lab&) = delete;

  // Whether the namespaces exist; if not, why (sw-netns's error: not root, no CAP_NET_ADMIN).
  bool made() const { return mMade; }
  const std::string& why() const { return mWhy; }
  const std::string& name() const { return mName; }

  // sw-netns shape/link; the command's status and output. A delay ("5ms", each way) goes
  // through netem where the kernel has it, else through sw-netns's delay line.
  CommandResult shape(char link, const std::string& rate, const std::string& delay = "") const {
    return netns("shape " + mName + " " + link + " " + rate + " " + delay);
  }
  CommandResult setLink(char link, bool up) const {
    return netns("link " + mName + " " + link + (up ? " up" : " down"));
  }

  // argv running `argv` on host h ('a', 'b' or 'c'), under `timeout -k 5 seconds`.
  std::vector<std::string> on(char host, const std::vector<std::string>& argv, int seconds) const {
    std::vector<std::string> line = {"/usr/bin/timeout",
                                     "-k",
                                     "5",
                                     std::to_string(seconds),
                                     sourcePath("tools/netns/sw-netns"),
                                     "exec",
                                     mName,
                                     std::string(1, host)};
    line.insert(line.end(), argv.begin(), argv.end());
    return line;
  }

  // ping's smallest round trip from host h to `address` in ms (5 echoes, 0.2 s apart), or -1
  // when no echo came back.
  double pingMinMs(char host, const std::string& address) const {
    const CommandResult r =
        runCommand("timeout -k 5 15 " + sourcePath("tools/netns/sw-netns") + " exec " + mName +
                   " " + host + " ping -n -q -c 5 -i 0.2 -W 1 " + address + " 2>&1");
    const size_t at = r.output.find("min/avg/max");
    const size_t eq = at == std::string::npos ? at : r.output.find("= ", at);
    return eq == std::string::npos ? -1 : std::atof(r.output.c_str() + eq + 2);
  }

  // The inode of host h's network namespace, to tell which host a process runs on.
  ino_t namespaceInode(char host) const {
    struct stat st {};
    const std::string path = "/run/netns/" + mName + "-" + host;
    return ::stat(path.c_str(), &st) == 0 ? st.st_ino : 0;
  }

 private:
  CommandResult netns(const std::string& args) const {
    return runCommand("timeout -k 5 30 " + sourcePath("tools/netns/sw-netns") + " " + args +
                      " 2>&1");
  }

  std::string mName;
  bool mMade = false;
  std::string mWhy;
};

// A compositor group started on host a with sw-display's printed `line`, its ranks on
// `hosts` (addresses, one slot each, filled in order: rank 0 on the first), its files in
// `scratch` named after `tag`.
inline std::unique_ptr<SessionChild> startGroupOn(const Lab& lab, const ScratchDir& scratch,
                                                  const std::string& line,
                                                  const std::vector<std::string>& hosts,
                                                  const std::string& tag) {
  std::string hostfile;
  for (const std::string& h : hosts) hostfile += h + " slots=1\n";
  writeText(scratch.file(tag + ".hosts"), hostfile);
  const std::string sessionDir = scratch.file("ompi-" + tag);
  std::filesystem::create_directories(sessionDir);
  const char* path = std::getenv("PATH");
  const std::string compositorDir =
      std::filesystem::path(toolPath("sw-compositor")).parent_path().string();
  return std::make_unique<SessionChild>(
      lab.on('a', {"/bin/sh", "-c", line}, 120),
      std::vector<std::string>{
          "PATH=" + compositorDir + ":" + (path ? path : "/usr/bin:/bin"),
          "OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
          "OMPI_MCA_orte_tmpdir_base=" + sessionDir, "SW_NETNS_LAB=" + lab.name(),
          "OMPI_MCA_plm_rsh_agent=" + sourcePath("tools/netns/netns-rsh"),
          "OMPI_MCA_orte_default_hostfile=" + scratch.file(tag + ".hosts"),
          "OMPI_MCA_oob_tcp_if_include=10.77.0.0/16", "OMPI_MCA_btl_tcp_if_include=10.77.0.0/16"},
      scratch.file(tag + ".stdout"), scratch.file(tag + ".stderr"));
}

}  // namespace sw::test::netns
