#pragma once
// `sw-bench paper`: the experiments of Schulze & Lang's section 4, each selectable by the
// paper's number, each writing DIR/<figure>.json, .md and .png (paper_report.h), measured by
// the project's own benchmark programs (paper_figures.h). What each figure measures, the
// command and a run's results: docs/benchmarks.md, "The paper's experiments".
//
//   sw-bench paper --figure 10 --out DIR        one figure (6, 7, 8, table1, 9, 10, 11,
//   sw-bench paper --all --out DIR              stereo, pipelining; comma list or repeated)
//
// --frames N shrinks (or grows) every experiment's frame count; --volume replaces the
// paper's engines (a tiny one for the tests).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sw-bench/paper_figures.h"

namespace sw::bench {

class PaperCommand {
 public:
  void add(CLI::App& app);
  bool chosen() const { return mCommand != nullptr && mCommand->parsed(); }
  // Runs the figures asked for. A bad flag is one line on stderr and status 1 before anything
  // runs; a figure whose tool fails is one line and the others still run (status 1 at the
  // end).
  int run() const;

 private:
  CLI::App* mCommand = nullptr;
  std::vector<std::string> mFigures;
  bool mAll = false;
  std::string mPython = "/usr/bin/python3";
  PaperSettings mSettings;
};

// Every figure id, in the order --all runs them.
const std::vector<std::string>& paperFigureIds();

}  // namespace sw::bench
