#include "sw-display/display_quality.h"

#include <algorithm>
#include <cstdio>

#include "bench_support.h"

namespace sw::display {

namespace {
// The newest frame's weight in the smoothed overhead: a PNG or a window swap that is slow once
// moves the budget by a third of it, not all of it.
constexpr double kOverheadSmoothing = 0.3;
// However large the overhead, each pipe keeps this share of the target period: with less, no
// quality in the range meets the target, and the lowest is picked anyway.
constexpr double kMinBudgetShare = 0.2;
// The rate's integral term: each moving frame's period error (clipped to half the target period,
// so one frame a loaded machine stalled is half a period late, not ten) adds 5 % of itself to
// the correction taken off the budget, which stays within half the target period. It removes
// the bias the other terms leave: the controllers smooth the cost in log space (a median),
// while the rate is frames over time (the mean period, which a loaded machine's slow frames
// pull above the median). 5 % a frame takes ~20 frames, slower than the controllers, so
// the two do not fight.
constexpr double kRateGain = 0.05;
constexpr double kMaxRateError = 0.5;
constexpr double kMaxCorrection = 0.5;
}  // namespace

DisplayQuality::DisplayQuality(const tools::AdaptiveChoices& choices, size_t pipes,
                               double initialQuality)
    : mChoices(choices), mAssigned(pipes), mQualities(pipes) {
  for (size_t p = 0; p < pipes; ++p) mControllers.emplace_back(choices.settings, initialQuality);
}

void DisplayQuality::assign(const stereo::PoseSample& pose, std::vector<pipes::PipeJob>& jobs) {
  const double nowMs = mClock.elapsedMs();
  const double target = mChoices.targetMs();
  if (!mStartsMs.empty() && mPipeMs > 0.0) {
    const double periodMs = nowMs - mStartsMs.back();
    const double overhead = std::max(0.0, periodMs - mPipeMs);
    mOverheadMs =
        mOverheadMs ? *mOverheadMs + kOverheadSmoothing * (overhead - *mOverheadMs) : overhead;
    // Only frames that regulated the rate count: a refining frame is slow on purpose, and a
    // frame whose pipes all sat at the top of the range was fast with nothing left to give
    // (counting it would wind the correction up while nothing can act on it).
    if (mMoving && !mRefining && mRegulating)
      mCorrectionMs = std::clamp(
          mCorrectionMs + kRateGain * std::clamp(periodMs - target, -kMaxRateError * target,
                                                 kMaxRateError * target),
          -kMaxCorrection * target, kMaxCorrection * target);
  }
  mStartsMs.push_back(nowMs);
  mMoving = mLastPose && stereo::poseMoved(*mLastPose, pose);
  mLastPose = pose;
  mBudgetMs =
      std::max(kMinBudgetShare * target, target - mOverheadMs.value_or(0.0) - mCorrectionMs);
  for (size_t p = 0; p < jobs.size() && p < mControllers.size(); ++p) {
    const double q = mControllers[p].next(mBudgetMs, mMoving);
    mAssigned[p] = jobs[p].culled ? std::nullopt : std::optional<double>(q);
    jobs[p].quality = mAssigned[p];
  }
}

void DisplayQuality::record(const pipes::FrameReport& report, nlohmann::json& frameStats) {
  double pipeMs = 0.0, slowestMs = 0.0;
  int regulating = 0;
  bool refining = false;
  for (size_t p = 0; p < report.pipes.size() && p < mControllers.size(); ++p) {
    const pipes::PipeReport& r = report.pipes[p];
    tools::QualityController& c = mControllers[p];
    refining |= c.refining();
    // A pipe whose group classified a new axis this frame (setup) measured the
    // classification, not what its quality costs: its controller learns nothing from it.
    if (r.status == pipes::PipeStatus::kFresh && r.setup.empty()) {
      const double q = r.timings.quality;
      c.measured(q, r.doneMs);
      mQualities[p].push_back(q);
      // The pipes still regulating (below the top quality) set the overhead: see the header.
      if (q < mChoices.settings.maxQuality) {
        pipeMs += r.doneMs;
        ++regulating;
      }
      slowestMs = std::max(slowestMs, r.doneMs);
    } else if (r.status == pipes::PipeStatus::kStale && mAssigned[p]) {
      c.missed(*mAssigned[p], mBudgetMs);
    }
  }
  // A frame the barrier held for setup is long for that reason alone: its period sets no
  // overhead and no rate correction (assign skips a frame with no pipe time).
  mPipeMs = report.setup > 0 ? 0.0 : regulating > 0 ? pipeMs / regulating : slowestMs;
  mRefining = refining;
  mRegulating = regulating > 0;
  frameStats["adaptive"] = {{"start_ms", mStartsMs.empty() ? 0.0 : mStartsMs.back()},
                            {"moving", mMoving},
                            {"refining", refining},
                            {"budget_ms", mBudgetMs},
                            {"overhead_ms", mOverheadMs.value_or(0.0)},
                            {"correction_ms", mCorrectionMs}};
}

double DisplayQuality::achievedFps() const {
  // Frame starts of the second half: the first half is where the qualities settle.
  const size_t n = mStartsMs.size();
  if (n < 4) return 0.0;
  const size_t first = n / 2;
  const double spanMs = mStartsMs[n - 1] - mStartsMs[first];
  return spanMs > 0.0 ? 1000.0 * static_cast<double>(n - 1 - first) / spanMs : 0.0;
}

std::string DisplayQuality::summary(const std::vector<std::string>& pipeNames) const {
  char line[160];
  std::snprintf(line, sizeof line,
                "adaptive quality: target %.1f frames/s, achieved %.1f over the second half of "
                "the frames; quality range %g..%g, median per pipe:",
                mChoices.targetFps, achievedFps(), mChoices.settings.minQuality,
                mChoices.settings.maxQuality);
  std::string text = line;
  for (size_t p = 0; p < pipeNames.size() && p < mQualities.size(); ++p) {
    std::snprintf(line, sizeof line, " %.3f", tools::median(mQualities[p]));
    text += " " + pipeNames[p] + line;
  }
  return text;
}

nlohmann::json DisplayQuality::statsJson(const std::vector<std::string>& pipeNames) const {
  nlohmann::json median = nlohmann::json::object();
  for (size_t p = 0; p < pipeNames.size() && p < mQualities.size(); ++p)
    median[pipeNames[p]] = mQualities[p].empty() ? nlohmann::json(nullptr)
                                                 : nlohmann::json(tools::median(mQualities[p]));
  return {{"target_fps", mChoices.targetFps},
          {"achieved_fps", achievedFps()},
          {"quality_range", {mChoices.settings.minQuality, mChoices.settings.maxQuality}},
          {"median_quality", median}};
}

}  // namespace sw::display
