#include "common/quality_controller.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace sw::tools {

QualityController::QualityController(const QualitySettings& settings, double initialQuality)
    : mSettings(settings), mQuality(0.0) {
  SW_CHECK(settings.minQuality > 0.0);
  SW_CHECK_LE(settings.minQuality, settings.maxQuality);
  SW_CHECK(settings.costExponent > 0.0);
  SW_CHECK(settings.smoothing > 0.0 && settings.smoothing <= 1.0);
  SW_CHECK_GE(settings.deadBand, 0.0);
  SW_CHECK(settings.maxStepDown > 0.0 && settings.maxStepDown <= 1.0);
  SW_CHECK_GE(settings.maxStepUp, 1.0);
  SW_CHECK_GE(settings.refineStep, 1.0);
  SW_CHECK_GE(settings.settleFrames, 0);
  mQuality = clamped(initialQuality);
}

double QualityController::clamped(double quality) const {
  return std::clamp(quality, mSettings.minQuality, mSettings.maxQuality);
}

void QualityController::measured(double frameQuality, double costMs) {
  if (!(frameQuality > 0.0 && std::isfinite(frameQuality) && costMs > 0.0 && std::isfinite(costMs)))
    return;
  const double logK = std::log(costMs) - mSettings.costExponent * std::log(frameQuality);
  if (!mLogK) {
    mLogK = logK;
    return;
  }
  // One frame moves the model by at most a factor kMaxInnovation before smoothing: a frame that
  // a loaded machine made ten times slower is one slow frame, not a new machine.
  const double innovation =
      std::clamp(logK - *mLogK, -std::log(kMaxInnovation), std::log(kMaxInnovation));
  *mLogK += mSettings.smoothing * innovation;
}

void QualityController::missed(double frameQuality, double budgetMs) {
  measured(frameQuality, kMissedCostFactor * budgetMs);
}

std::optional<double> QualityController::msAtQualityOne() const {
  if (!mLogK) return std::nullopt;
  return std::exp(*mLogK);
}

double QualityController::next(double budgetMs, bool moving) {
  mStillFrames = moving ? 0 : mStillFrames + 1;
  const bool wasRefining = mRefining;
  mRefining = mStillFrames > mSettings.settleFrames;
  if (mRefining) {
    mQuality = clamped(mQuality * mSettings.refineStep);
    return mQuality;
  }
  if (!mLogK || !(budgetMs > 0.0) || !std::isfinite(budgetMs)) return mQuality;
  const double e = mSettings.costExponent;
  const double wanted = clamped(std::exp((std::log(budgetMs) - *mLogK) / e));
  if (wasRefining) {
    // Motion after a still spell: the refined image is far over budget; drop to the rate at once.
    mQuality = std::min(mQuality, wanted);
    return mQuality;
  }
  // The model's cost at the current quality against the budget: inside the dead band, stay.
  const double costRatio = std::exp(*mLogK) * std::pow(mQuality, e) / budgetMs;
  if (std::abs(std::log(costRatio)) < std::log1p(mSettings.deadBand)) return mQuality;
  const double step = std::clamp(wanted / mQuality, mSettings.maxStepDown, mSettings.maxStepUp);
  mQuality = clamped(mQuality * step);
  return mQuality;
}

}  // namespace sw::tools
