#pragma once
// `sw-bench trade`: the speed/accuracy sweep as a subcommand of sw-bench (sw-bench alone keeps
// its benchmark path). Flags, defaults and what each row means: docs/speed-vs-accuracy.md.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/render_flags.h"

namespace sw::bench {

class TradeCommand {
 public:
  void add(CLI::App& app);
  bool chosen() const { return mCommand != nullptr && mCommand->parsed(); }
  // Runs the sweep and writes its outputs; a user-fixable error is one line on stderr and
  // status 1.
  int run() const;

 private:
  CLI::App* mCommand = nullptr;
  std::vector<std::string> mVolumes;
  std::string mViews = "far,near,inside,wide";
  std::string mSize = "256x256";
  int mFrames = 4, mRepeats = 3;
  double mStepDeg = 1.0;
  bool mPeers = false, mQuick = false;
  std::string mJson, mMarkdown, mVtkPython;
  sw::tools::RenderFlags mRender{{.quality = 1.0, .threads = 1}};
};

}  // namespace sw::bench
