#include "common/interaction_quality.h"

#include <algorithm>

namespace sw::tools {

InteractionQuality::InteractionQuality(const InteractionSettings& settings) : mSettings(settings) {}

void InteractionQuality::moved(double nowS) {
  mLastMoveS = nowS;
  mStale = true;
}

void InteractionQuality::changed() { mStale = true; }

bool InteractionQuality::moving(double nowS) const {
  return mLastMoveS && nowS - *mLastMoveS < mSettings.settleS;
}

double InteractionQuality::coarseQuality(double refined) const {
  return std::min(refined, std::max(mSettings.coarseFloor, refined * mSettings.coarseFactor));
}

std::optional<double> InteractionQuality::frameQuality(double nowS, double refined) const {
  if (moving(nowS)) return mStale ? std::optional<double>(coarseQuality(refined)) : std::nullopt;
  if (mStale || mShownCoarse) return refined;
  return std::nullopt;
}

void InteractionQuality::drawn(double nowS, double refined) {
  mShownCoarse = moving(nowS) && coarseQuality(refined) != refined;
  mStale = false;
}

}  // namespace sw::tools
