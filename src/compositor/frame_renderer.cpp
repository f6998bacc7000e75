#include "compositor/frame_renderer.h"

#include <algorithm>
#include <utility>

#include "compositor/frame_memory.h"
#include "core/stopwatch.h"

namespace sw::compositor {

namespace {
// Row blocks per thread and part. Rows differ in cost (the volume's silhouette), and
// blocks are handed out in order, so more blocks even out the threads' shares: sw-bench
// --threads 2 measured 2, 4, 8 and 16 twice each, and 8 gave the shortest frames (by 4-6 %
// against 2; 16 lost again to the per-block set-up).
constexpr int kTasksPerThread = 8;
}  // namespace

FrameResult renderFrame(ShearWarpRenderer& renderer, const CameraSpec& camera,
                        const FrameSettings& settings, FrameBuffers& buffers) {
  return renderFrame(renderer, viewSpecOf(camera, settings.width, settings.height), settings,
                     buffers);
}

FrameResult renderFrame(ShearWarpRenderer& renderer, const ViewSpec& view,
                        const FrameSettings& settings, FrameBuffers& buffers) {
  FrameResult result;
  const volume::Volume& volume = renderer.volume();
  const int threads = settings.threads > 0 ? settings.threads : ThreadPool::hardwareThreads();
  if (!buffers.pool) buffers.pool = std::make_shared<ThreadPool>(threads);
  buffers.pool->resize(threads);
  // The workers may have slept since the last frame (a display waiting for its next pose, a
  // benchmark running its peers): waking them now overlaps their wake-up (55 us here) with
  // the planning and table building below (core/thread_pool.h).
  buffers.pool->wake();
  Stopwatch clock;
  FramePlan framePlan = planFrame(view, volume.dims(), volume.spacing(), settings.quality);
  result.plan = std::move(framePlan.plan);
  result.planMs = clock.elapsedMs();
  CompositeOptions options = settings.options;
  options.halfSpace = framePlan.halfSpaceIndex;
  const PixelLayout layout = renderer.intermediateLayout(options);
  checkIntermediateLimits(result.plan, settings.quality, "frame");
  if (settings.memoryBudgetBytes > 0)
    volume::checkMemoryTotal(
        frameMemoryItems(renderer, result.plan, layout, view.width, view.height, options),
        settings.memoryBudgetBytes, "frame", "lower --quality or --size");
  clock.restart();
  for (const Factorization& f : result.plan.parts) renderer.prepare(f, settings.options);
  result.setupMs = clock.elapsedMs();

  const std::vector<Factorization>& parts = result.plan.parts;
  buffers.intermediate.resize(parts.size());
  clock.restart();
  // Tasks are blocks of rows of any part, kTasksPerThread per thread and part, so the slices
  // stream through memory once per block; each worker keeps its own statistics and clears
  // the rows it composites.
  struct Task {
    size_t part;
    int first, last;
  };
  std::vector<Task> tasks;
  for (size_t p = 0; p < parts.size(); ++p) {
    buffers.intermediate[p].reshape(parts[p].imageWidth, parts[p].imageHeight, layout);
    buffers.intermediate[p].setTint(renderer.intermediateTint(options));
    const int height = parts[p].imageHeight;
    const int rowsPerTask =
        threads == 1 ? std::max(1, height) : std::max(8, height / (kTasksPerThread * threads));
    for (int first = 0; first < height; first += rowsPerTask)
      tasks.push_back({p, first, std::min(first + rowsPerTask, height)});
  }
  std::vector<CompositeStats> perThread(static_cast<size_t>(threads));
  buffers.pool->run(tasks.size(), [&](size_t t, int worker) {
    IntermediateImage& image = buffers.intermediate[tasks[t].part];
    image.clearRows(tasks[t].first, tasks[t].last);
    renderer.compositeRows(parts[tasks[t].part], options, image, tasks[t].first, tasks[t].last,
                           &perThread[static_cast<size_t>(worker)]);
  });
  for (const CompositeStats& st : perThread) result.stats.add(st);
  result.compositeMs = clock.elapsedMs();

  if (buffers.screen.width() != view.width || buffers.screen.height() != view.height) {
    buffers.screen = Image(view.width, view.height);
    buffers.footprint.forget();
  }
  clock.restart();
  result.warpedPixels = warpPlanToScreen(result.plan, buffers.intermediate, settings.background,
                                         buffers.screen, buffers.pool.get(), buffers.footprint);
  result.warpMs = clock.elapsedMs();
  return result;
}

}  // namespace sw::compositor
