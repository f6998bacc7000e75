#pragma once
// ThreadScaling: sw-bench --scaling-threads N, the speed-up of N threads over --threads
// measured frame by frame in one run (docs/benchmarks.md, "Two threads").
//
// Two runs of sw-bench, one per thread count, compare frames measured minutes apart, and this
// machine's speed drifts by tens of percent over minutes: the one-thread frame moved between
// 3.7 and 4.9 ms from run to run within five minutes. So every shear-warp frame is rendered a
// second time with N threads right after the --threads one (same camera, same classified
// volume, its own images and pool), and the speed-up is taken per frame, from the two frames
// rendered next to each other, then the median over frames ("paired"); the ratio of the two
// series' medians is reported beside it. The N-thread image must equal the --threads one bit
// for bit (the row partition and thread count never change a pixel, shear-warp.md), which
// the run reports as a check that the two columns drew the same frame.

#include <nlohmann/json.hpp>

#include "compositor/frame_renderer.h"
#include "sw-bench/shear_warp_series.h"

namespace sw::bench {

struct ThreadScaling {
  compositor::FrameSettings settings;  // the run's, with threads = N
  compositor::FrameBuffers perspectiveBuffers, parallelBuffers;
  ShearWarpSeries perspective, parallel;
  bool imagesIdentical = true;  // every N-thread screen equal to the --threads one
};

// {"threads", "images_identical", "perspective_median_ms", "parallel_median_ms", and per
// projection and stage (frame, composite, warp) "speedup_<projection>_<stage>" (paired
// median) and "speedup_<projection>_<stage>_of_medians"}: base is the --threads column.
nlohmann::json threadScalingJson(const ThreadScaling& scaling, int threadsUsed,
                                 const ShearWarpSeries& basePerspective,
                                 const ShearWarpSeries& baseParallel);

// base[f] / scaled[f] for every frame f both have, the median of those that are defined
// (positive finite denominators); nullopt when none is.
std::optional<double> pairedSpeedup(const std::vector<double>& base,
                                    const std::vector<double>& scaled);

}  // namespace sw::bench
