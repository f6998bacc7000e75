#pragma once
// One shear-warp frame from a camera, the way every program drives the renderer: camera
// matrices, the view plan (one factorization or the pyramids), classification of any new
// axis (timed as setup, apart from the frame), compositing of every part's rows on a
// persistent thread pool (core/thread_pool.h), and the CPU warp (screen_warp.h) on the same
// pool. The images and the pool persist across frames (FrameBuffers), so once the sizes
// settle a frame reallocates no pixel buffer and starts no thread; it still makes its small
// per-frame containers (the plan, the task list, per-worker statistics).

#include <memory>
#include <vector>

#include "compositor/intermediate_image.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "compositor/view_spec.h"
#include "core/camera_spec.h"
#include "core/image.h"
#include "core/thread_pool.h"

namespace sw::compositor {

struct FrameSettings {
  int width = 512, height = 512;
  double quality = 1.0;
  CompositeOptions options;  // halfSpace is filled from the camera
  glm::dvec3 background{0.0};
  int threads = 1;  // 0: all cores
  // The run's memory budget (volume/memory_budget.h), checked with frameMemoryItems before
  // the frame classifies or allocates anything; 0: not checked.
  uint64_t memoryBudgetBytes = 0;
};

// What a frame loop keeps from frame to frame: the images and the worker threads, so that
// a frame reuses their memory (an image grows only when a part's image or the screen does)
// and starts no thread.
struct FrameBuffers {
  std::vector<IntermediateImage> intermediate;  // one per plan part
  // The warp's output. Between frames it is the warp's alone: a caller that writes into it
  // must call footprint.forget() (the next warp then writes every pixel again).
  Image screen;
  WarpFootprint footprint;           // what the last warp left in screen (screen_warp.h)
  std::shared_ptr<ThreadPool> pool;  // made (and resized) by renderFrame
};

struct FrameResult {
  ViewPlan plan;
  CompositeStats stats;
  double planMs = 0.0, setupMs = 0.0, compositeMs = 0.0, warpMs = 0.0;
  int64_t warpedPixels = 0;  // screen pixels the warp sampled for (see warpPlanToScreen)
};

// Renders into buffers.screen (resized to width x height). Throws sw::Error for a bad camera
// or view (as cameraMatrices and planView do), and before allocating anything for a view
// whose intermediate images are over the limits or whose memory is over
// settings.memoryBudgetBytes (frame_memory.h).
FrameResult renderFrame(ShearWarpRenderer& renderer, const CameraSpec& camera,
                        const FrameSettings& settings, FrameBuffers& buffers);
// The same from a view as a frame request carries it (settings.width and height are ignored:
// the view has its own viewport).
FrameResult renderFrame(ShearWarpRenderer& renderer, const ViewSpec& view,
                        const FrameSettings& settings, FrameBuffers& buffers);

}  // namespace sw::compositor
