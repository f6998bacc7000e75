#pragma once
// The adaptive quality flags sw-display and sw-view share (docs/speed-vs-accuracy.md,
// "Adaptive quality"):
//   --target-fps F          in (0, 1000]: pick each pipe's quality every frame to hold F frames
//                           per second while the view moves (off by default)
//   --quality-range LO:HI   the qualities it may pick, 0 < LO <= HI <= 16 (default 0.25:2);
//                           --quality is the first frame's, clamped into the range
// resolve() checks them by the grammar of flag_grammar.h and throws sw::Error naming the flag.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/quality_controller.h"

namespace sw::tools {

struct AdaptiveChoices {
  double targetFps = 0.0;
  QualitySettings settings;  // minQuality and maxQuality from --quality-range
  double targetMs() const { return 1000.0 / targetFps; }
};

class AdaptiveFlags {
 public:
  void add(CLI::App& app);
  // nullopt without --target-fps; --quality-range alone is an error (it would do nothing).
  std::optional<AdaptiveChoices> resolve() const;

 private:
  std::string mTargetFps;
  std::string mRange = "0.25:2";
  CLI::Option* mRangeOption = nullptr;
};

}  // namespace sw::tools
