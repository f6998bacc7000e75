// Child runs of sw-bench paper: see paper_tools.h.

#include "sw-bench/paper_tools.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/stopwatch.h"
#include "process/child_process.h"

#ifndef SW_BENCH_SOURCE_DIR
#error "SW_BENCH_SOURCE_DIR names the source tree (tools/sw-bench/CMakeLists.txt)"
#endif

namespace sw::bench {
namespace {

std::string selfFolder() {
  char self[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return {};
  const std::string path(self, static_cast<size_t>(n));
  return path.substr(0, path.rfind('/'));
}

}  // namespace

std::string siblingTool(const std::string& name) {
  const std::string folder = selfFolder();  // .../tools/sw-bench
  if (!folder.empty()) {
    const std::string sibling = folder.substr(0, folder.rfind('/')) + "/" + name + "/" + name;
    if (::access(sibling.c_str(), X_OK) == 0) return sibling;
  }
  return name;
}

std::string selfProgram() {
  const std::string folder = selfFolder();
  return folder.empty() ? "sw-bench" : folder + "/sw-bench";
}

std::string sourceDir() { return SW_BENCH_SOURCE_DIR; }

double runTool(const ToolRun& run) {
  process::ChildOptions options;
  options.argv = run.argv;
  options.env = run.env;
  options.stderrPath = run.logPath;
  const Stopwatch clock;
  process::ChildProcess child(options);
  // stop() closes stdin (the tools read none) and waits up to the timeout for the exit,
  // then ends the child's process group: mpirun and its ranks go with it.
  const std::optional<int> status = child.stop(run.timeoutS);
  const double wallS = clock.elapsedMs() / 1e3;
  if (!status ||
      std::find(run.okStatuses.begin(), run.okStatuses.end(), *status) == run.okStatuses.end()) {
    const std::string why =
        !status ? (wallS >= run.timeoutS
                       ? "timed out after " + std::to_string(run.timeoutS) + " s and was killed"
                       : "was killed by a signal")
                : "exited with status " + std::to_string(*status);
    fail(run.argv[0],
         why + " (" + process::lastLogLine(run.logPath) + "; log " + run.logPath + ")");
  }
  return wallS;
}

std::string commandText(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& arg : argv) {
    const bool plain = arg.find_first_of(" '\"$*?;&|<>()") == std::string::npos && !arg.empty();
    text += (text.empty() ? "" : " ") + (plain ? arg : "'" + arg + "'");
  }
  return text;
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "the tool wrote no JSON here");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    fail(path, std::string("not JSON: ") + e.what());
  }
}

}  // namespace sw::bench
