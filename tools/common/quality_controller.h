#pragma once
// QualityController: one pipe's quality (intermediate pixels per voxel, --quality), picked frame
// by frame so that the pipe's frame cost meets a budget, the trade of docs/speed-vs-accuracy.md
// used live (its section "Adaptive quality" is the design; sw-display and sw-view use this).
//
// Cost model: a frame at quality q costs about k q^e ms with e = 2 (the intermediate image's
// pixels, and so the samples composited, grow with q^2: docs/shear-warp.md, "--quality q"). k
// is measured, never assumed: every frame's cost over q^e, smoothed exponentially in log space
// (weight `smoothing` for the newest; one frame's own deviation clipped to a factor of 2 first),
// so one slow frame moves it by a fraction only. The next
// quality is what the model says meets the budget, (budget / k)^(1/e), then
// - a dead band: while the model's cost at the current quality is within deadBand (relative) of
//   the budget, the quality stays; noise in the measured cost does not make the image change
//   resolution from one frame to the next;
// - a bounded step: at most maxStepDown / maxStepUp times the current quality per frame, down
//   faster than up (a missed rate is worse than a coarse image);
// - clamps to [minQuality, maxQuality].
// k is measured at the quality in use, so the fixed point is where the measured cost equals the
// budget whatever the true exponent: a fixed cost per frame (the warp to the screen) makes the
// cost fall slower than q^2, and the controller then takes a few more frames, not a wrong quality.
//
// Motion rule: `moving` says the view changed since the last frame (the head or the volume moved
// by more than a threshold: stereo/pose_motion.h; a drag in sw-view). While it moves, and for
// settleFrames frames after, the quality is the rate's, as above. Once still that long, the view
// refines: the quality climbs by refineStep a frame up to maxQuality whatever the budget (a still
// view needs accuracy, not a rate), while the model keeps learning; when motion starts again the
// quality drops at once, without the step bound, to what the model says meets the budget.
//
// Frames, not seconds, are the clock: the controller is deterministic and tested without timing.
// Never throws once constructed.

#include <optional>

namespace sw::tools {

struct QualitySettings {
  double minQuality = 0.25;
  double maxQuality = 2.0;
  double costExponent = 2.0;  // e of the cost model k q^e
  double smoothing = 0.3;     // the newest measurement's weight in log k, (0, 1]
  double deadBand = 0.05;     // relative cost error that leaves the quality unchanged
  double maxStepDown = 0.7;   // per frame, quality times at least this ...
  double maxStepUp = 1.15;    // ... and at most this
  double refineStep = 1.25;   // per still frame while refining
  int settleFrames = 5;       // still frames before the view refines
};

class QualityController {
 public:
  // Requires 0 < minQuality <= maxQuality and the other settings in their ranges (SW_CHECK).
  QualityController(const QualitySettings& settings, double initialQuality);

  // The quality of the next frame.
  double quality() const { return mQuality; }
  // A frame drawn at `frameQuality` cost costMs. A cost or quality that is not positive and
  // finite carries no information and is ignored.
  void measured(double frameQuality, double costMs);
  // A frame drawn at `frameQuality` missed its deadline (its cost is unknown, only that it was
  // over budget): counted as kMissedCostFactor times the budget.
  void missed(double frameQuality, double budgetMs);
  // Picks (and returns) the next frame's quality for a frame budget of budgetMs.
  double next(double budgetMs, bool moving);

  bool refining() const { return mRefining; }
  // k of the model: the cost in ms at quality 1; nullopt before the first measurement.
  std::optional<double> msAtQualityOne() const;

  static constexpr double kMissedCostFactor = 2.0;
  // One measurement moves k by at most this factor (before smoothing) either way.
  static constexpr double kMaxInnovation = 2.0;

 private:
  double clamped(double quality) const;

  QualitySettings mSettings;
  double mQuality;
  std::optional<double> mLogK;  // natural log of k
  int mStillFrames = 0;
  bool mRefining = false;
};

}  // namespace sw::tools
