#pragma once
// How `sw-bench paper` (paper_command.h) drives shearwall's own benchmark programs: each
// experiment is one of them run to completion as a child process (tools/process), its
// --json or --stats file read back, so that the paper's figures are measured by the same
// code that docs/benchmarks.md's tables are, never by a second copy of it. Every run has a
// timeout; a program that fails or times out is an sw::Error naming it, its exit and the
// last line of its log.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sw::bench {

// The program tools/<name>/<name> of this build (beside sw-bench's own folder), or `name`
// on PATH when there is none.
std::string siblingTool(const std::string& name);
// sw-bench itself (for the reference frames of Fig. 11).
std::string selfProgram();
// The source tree: config/ and tools/plot_paper.py live there.
std::string sourceDir();

struct ToolRun {
  std::vector<std::string> argv;
  std::vector<std::string> env;  // NAME=VALUE added to ours
  std::string logPath;           // the child's stdout and stderr
  double timeoutS = 900.0;
  std::vector<int> okStatuses{0};  // exits that are results (sw-display: 3, a pipe went stale)
};

// Runs to completion and returns the wall time in seconds; throws sw::Error when the program
// cannot start, exits with a status not in okStatuses or outlives timeoutS (then it is
// killed).
double runTool(const ToolRun& run);

// The command line as a user would type it (for the figures' "commands" and the docs).
std::string commandText(const std::vector<std::string>& argv);

// Parses a JSON file a tool wrote; throws sw::Error naming the file.
nlohmann::json readJsonFile(const std::string& path);

}  // namespace sw::bench
