#pragma once
// sw-view --target-fps: the frame rate held while the view moves (docs/speed-vs-accuracy.md,
// "Adaptive quality"). The interaction policy (common/interaction_quality.h) still says when a
// frame is drawn and that the frame after the motion is refined; while the pointer moves, the
// coarse frames take their quality from a QualityController (common/quality_controller.h) fed
// with each moving frame's render cost, against the target period less what the loop spends
// around the renderer (events, panels, the window's draw and swap: measured, smoothed). The
// "Frame rate" panel switches it on and off and sets the target and the range.

#include <optional>

#include "common/adaptive_flags.h"
#include "common/quality_controller.h"

namespace sw::tools {

class ViewRate {
 public:
  // From --target-fps (nullopt: off until the panel switches it on).
  ViewRate(const std::optional<AdaptiveChoices>& choices, double initialQuality);

  bool on() const { return mOn; }
  // The quality of a moving frame at nowS (seconds, steady clock); call only when on().
  double movingQuality(double nowS);
  // The moving frame drawn at `quality` cost costMs to render, setupMs of it classifying (a
  // new principal axis or transfer function: FrameCost::setupMs). The controller learns the
  // cost without the setup, which the next frames at that quality do not pay again.
  void rendered(double quality, double costMs, double setupMs);
  // Motion stopped: the next moving frame starts a new period measurement.
  void stopped() { mLastFrameS.reset(); }
  // The "Frame rate" panel: on/off, target, range. True when something changed.
  bool drawControls();

 private:
  void restart();

  bool mOn = false;
  AdaptiveChoices mChoices;
  QualityController mController;
  std::optional<double> mLastFrameS;  // the previous moving frame's start
  double mLastRenderMs = 0.0;
  std::optional<double> mOverheadMs;  // smoothed: period minus render time
};

}  // namespace sw::tools
