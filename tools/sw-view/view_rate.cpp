#include "sw-view/view_rate.h"

#include <imgui.h>

#include <algorithm>

namespace sw::tools {

namespace {
constexpr double kOverheadSmoothing = 0.3;  // as sw-display's (sw-display/display_quality.cpp)
constexpr double kMinBudgetShare = 0.2;
constexpr double kDefaultTargetFps = 20.0;  // what the panel offers when no flag gave one

AdaptiveChoices choicesOr(const std::optional<AdaptiveChoices>& choices) {
  if (choices) return *choices;
  AdaptiveChoices c;
  c.targetFps = kDefaultTargetFps;
  return c;
}
}  // namespace

ViewRate::ViewRate(const std::optional<AdaptiveChoices>& choices, double initialQuality)
    : mOn(choices.has_value()),
      mChoices(choicesOr(choices)),
      mController(mChoices.settings, initialQuality) {}

void ViewRate::restart() {
  mController = QualityController(mChoices.settings, mController.quality());
  mLastFrameS.reset();
  mOverheadMs.reset();
}

double ViewRate::movingQuality(double nowS) {
  const double target = mChoices.targetMs();
  // A moving frame is drawn only after the pointer moved: a gap of more than twice the target
  // period is the pointer resting, not what the loop costs, and is not counted.
  const double periodMs = mLastFrameS ? 1000.0 * (nowS - *mLastFrameS) : 0.0;
  if (mLastFrameS && periodMs <= 2.0 * target) {
    const double overhead = std::max(0.0, periodMs - mLastRenderMs);
    mOverheadMs =
        mOverheadMs ? *mOverheadMs + kOverheadSmoothing * (overhead - *mOverheadMs) : overhead;
  }
  mLastFrameS = nowS;
  const double budget = std::max(kMinBudgetShare * target, target - mOverheadMs.value_or(0.0));
  return mController.next(budget, true);
}

void ViewRate::rendered(double quality, double costMs, double setupMs) {
  mLastRenderMs = costMs;  // the whole render: the period's overhead is what is left of it
  mController.measured(quality, std::max(costMs - setupMs, 0.0));
}

bool ViewRate::drawControls() {
  bool changed = ImGui::Checkbox("hold the frame rate while moving", &mOn);
  float fps = static_cast<float>(mChoices.targetFps);
  if (ImGui::SliderFloat("target fps", &fps, 1.0f, 120.0f, "%.0f", ImGuiSliderFlags_AlwaysClamp)) {
    mChoices.targetFps = fps;
    changed = true;
  }
  float range[2] = {static_cast<float>(mChoices.settings.minQuality),
                    static_cast<float>(mChoices.settings.maxQuality)};
  if (ImGui::SliderFloat2("quality range", range, 0.125f, 4.0f, "%.3f",
                          ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
    mChoices.settings.minQuality = std::min(range[0], range[1]);
    mChoices.settings.maxQuality = std::max(range[0], range[1]);
    changed = true;
  }
  if (mOn) ImGui::Text("moving frames at quality %.3f", mController.quality());
  if (changed) restart();
  return changed;
}

}  // namespace sw::tools
