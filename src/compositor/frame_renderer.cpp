#include "compositor/frame_renderer.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <utility>

#include "core/stopwatch.h"

namespace sw::compositor {

FrameResult renderFrame(ShearWarpRenderer& renderer, const CameraSpec& camera,
                        const FrameSettings& settings, FrameBuffers& buffers) {
  return renderFrame(renderer, viewSpecOf(camera, settings.width, settings.height), settings,
                     buffers);
}

FrameResult renderFrame(ShearWarpRenderer& renderer, const ViewSpec& view,
                        const FrameSettings& settings, FrameBuffers& buffers) {
  FrameResult result;
  const volume::Volume& volume = renderer.volume();
  Stopwatch clock;
  FramePlan framePlan = planFrame(view, volume.dims(), volume.spacing(), settings.quality);
  result.plan = std::move(framePlan.plan);
  result.planMs = clock.elapsedMs();
  clock.restart();
  for (const Factorization& f : result.plan.parts) renderer.prepare(f);
  result.setupMs = clock.elapsedMs();

  CompositeOptions options = settings.options;
  options.halfSpace = framePlan.halfSpaceIndex;
  const std::vector<Factorization>& parts = result.plan.parts;
  buffers.intermediate.resize(parts.size());
  clock.restart();
  // Tasks are blocks of rows of any part, about four per thread and part, so the slices
  // stream through memory once per block; each worker keeps its own statistics.
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, settings.threads > 0 ? settings.threads : hardware);
  struct Task {
    size_t part;
    int first, last;
  };
  std::vector<Task> tasks;
  for (size_t p = 0; p < parts.size(); ++p) {
    buffers.intermediate[p].resize(parts[p].imageWidth, parts[p].imageHeight);
    const int height = parts[p].imageHeight;
    const int rowsPerTask =
        threads == 1 ? std::max(1, height) : std::max(8, height / (4 * threads));
    for (int first = 0; first < height; first += rowsPerTask)
      tasks.push_back({p, first, std::min(first + rowsPerTask, height)});
  }
  std::atomic<size_t> nextTask{0};
  std::vector<CompositeStats> perThread(static_cast<size_t>(threads));
  const auto worker = [&](size_t id) {
    for (size_t t = nextTask++; t < tasks.size(); t = nextTask++)
      renderer.compositeRows(parts[tasks[t].part], options, buffers.intermediate[tasks[t].part],
                             tasks[t].first, tasks[t].last, &perThread[id]);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, static_cast<size_t>(t));
  worker(0);
  for (std::thread& t : pool) t.join();
  for (const CompositeStats& s : perThread) result.stats.add(s);
  result.compositeMs = clock.elapsedMs();

  if (buffers.screen.width() != view.width || buffers.screen.height() != view.height)
    buffers.screen = Image(view.width, view.height);
  clock.restart();
  warpPlanToScreen(result.plan, buffers.intermediate, settings.background, buffers.screen);
  result.warpMs = clock.elapsedMs();
  return result;
}

}  // namespace sw::compositor
