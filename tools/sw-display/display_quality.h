#pragma once
// sw-display --target-fps: one QualityController (common/quality_controller.h) per pipe, fed
// with that pipe's measured cost (its time from the frame's start to its image) each frame, and
// the budget they share (docs/speed-vs-accuracy.md, "Adaptive quality"). A frame's period is
// the slowest pipe's time plus what the loop does around the pipes (latching the head, the
// barrier, statistics, PNGs, windows). The overhead taken off the target period to make the
// budget is measured every frame and smoothed: the period minus the mean time of the pipes
// still regulating (fresh, below the top of the range). Against the mean, not the slowest, so
// that it also holds the slowest pipe's excess over the others (the pipes' times scatter around
// their budget, and the barrier waits for the slowest): once every pipe's time is the budget on
// average, the period is the target. Pipes at the top of the range are left out: they are
// faster than they need to be and would make the budget smaller for the others. A slow integral
// term on the period's error takes off what bias remains (display_quality.cpp says which).
//
// Per frame, on the frame loop's thread: assign() before the frame sync runs the frame (it sets
// each job's quality), record() after it (measurements in, quality and rate into the frame's
// --stats entry). Never throws.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/adaptive_flags.h"
#include "common/quality_controller.h"
#include "core/stopwatch.h"
#include "pipes/frame_sync.h"
#include "stereo/pose_motion.h"

namespace sw::display {

class DisplayQuality {
 public:
  DisplayQuality(const tools::AdaptiveChoices& choices, size_t pipes, double initialQuality);

  // Frame f's qualities into `jobs` (culled jobs keep none), from the frame before it and
  // whether `pose` moved since that frame's.
  void assign(const stereo::PoseSample& pose, std::vector<pipes::PipeJob>& jobs);
  // What frame f cost, into the controllers, and its qualities and timing into `frameStats`.
  void record(const pipes::FrameReport& report, nlohmann::json& frameStats);

  // The summary line and the --stats entry: target, achieved rate over the second half of the
  // frames (the steady part), each pipe's median quality.
  std::string summary(const std::vector<std::string>& pipeNames) const;
  nlohmann::json statsJson(const std::vector<std::string>& pipeNames) const;

 private:
  double achievedFps() const;

  tools::AdaptiveChoices mChoices;
  std::vector<tools::QualityController> mControllers;
  std::vector<std::optional<double>> mAssigned;  // this frame's quality per pipe (culled: none)
  std::vector<std::vector<double>> mQualities;   // per pipe, every frame it drew
  std::optional<stereo::PoseSample> mLastPose;
  Stopwatch mClock;                   // since the first assign
  std::vector<double> mStartsMs;      // each frame's start on mClock
  double mPipeMs = 0.0;               // the last recorded frame's pipe time (see the header)
  std::optional<double> mOverheadMs;  // smoothed
  double mCorrectionMs = 0.0;         // the rate's integral term (display_quality.cpp)
  double mBudgetMs = 0.0;
  bool mMoving = false, mRefining = false;  // of the frame last assigned / recorded
  bool mRegulating = false;                 // the last recorded frame had a pipe below the top
};

}  // namespace sw::display
