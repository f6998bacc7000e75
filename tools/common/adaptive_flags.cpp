#include "common/adaptive_flags.h"

#include <vector>

#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

void AdaptiveFlags::add(CLI::App& app) {
  app.add_option("--target-fps", mTargetFps,
                 "adaptive quality: pick each pipe's quality per frame to hold this frame rate "
                 "while the view moves, in (0, 1000] (default: off)");
  mRangeOption = app.add_option("--quality-range", mRange,
                                "with --target-fps: LO:HI, the qualities it may pick, "
                                "0 < LO <= HI <= 16")
                     ->capture_default_str();
}

std::optional<AdaptiveChoices> AdaptiveFlags::resolve() const {
  if (mTargetFps.empty()) {
    if (mRangeOption && mRangeOption->count() > 0)
      fail("--quality-range", "only means something with --target-fps F");
    return std::nullopt;
  }
  AdaptiveChoices c;
  c.targetFps =
      numberIn(mTargetFps, "--target-fps", "frames per second", Interval{0.0, 1000.0, true, false});
  const std::vector<std::string_view> ends = split(mRange, ':');
  if (ends.size() != 2) badValue("--quality-range", "LO:HI", mRange);
  c.settings.minQuality = numberIn(std::string(ends[0]), "--quality-range",
                                   "the lowest quality, in (0, 16]", kQualityRange);
  c.settings.maxQuality = numberIn(std::string(ends[1]), "--quality-range",
                                   "the highest quality, in (0, 16]", kQualityRange);
  if (c.settings.minQuality > c.settings.maxQuality)
    badValue("--quality-range", "LO <= HI", mRange);
  return c;
}

}  // namespace sw::tools
