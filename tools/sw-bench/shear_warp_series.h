#pragma once
// ShearWarpSeries: one shear-warp column of sw-bench (perspective or parallel), frame by
// frame, and the numbers reported from it.
//
// The frame time is the median of whole frames (plan + composite + warp of the same frame,
// summed, then the median over frames), not the sum of the stage medians: stages that are
// slow on different frames would otherwise add to a frame that never happened. The stage
// medians are reported beside it.
//
// The cost model, per frame and then the median over frames: wall-clock compositing ns per
// composited sample and per visited intermediate pixel-slice, the warp's ns per output
// pixel, and the counters of compositor::CompositeStats. A ratio over a counter that reads 0
// (not filled in by the renderer) is JSON null, never infinity.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "compositor/frame_renderer.h"

namespace sw::bench {

class ShearWarpSeries {
 public:
  enum class Stage { kFrame, kComposite, kWarp };
  static const char* stageName(Stage stage);  // "frame", "composite", "warp"

  void add(const compositor::FrameResult& result);

  size_t frames() const { return mFrameMs.size(); }
  const std::vector<double>& frameMs() const { return mFrameMs; }
  const std::vector<double>& stageMs(Stage stage) const;  // per frame, in frame order
  double frameMedianMs() const;                           // median of whole frames
  double compositeMedianMs() const;                       // median of the compositing stage alone
  // {"plan", "composite", "warp", "frame"}: the stage medians and the whole-frame median.
  nlohmann::json mediansJson() const;
  nlohmann::json costModelJson() const;
  double samplesMedian() const;
  // The median over frames of the warp's share of the whole frame (warp / frame of the same
  // frame): the "warp at most a fifth of the frame" of docs/performance.md, per frame so that
  // the machine's drift between frames cancels.
  std::optional<double> warpShareMedian() const;

 private:
  struct Counts {
    int64_t samples = 0, pixelsVisited = 0, runsVisited = 0, sliceRows = 0, bytesRead = 0,
            skippedOpaque = 0, skippedByRle = 0, warpedPixels = 0;
  };
  std::vector<double> mPlanMs, mCompositeMs, mWarpMs, mFrameMs;
  std::vector<Counts> mCounts;
};

// A value that may be missing, as JSON (null when missing).
nlohmann::json jsonOrNull(const std::optional<double>& value);

}  // namespace sw::bench
